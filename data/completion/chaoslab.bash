# chaoslab.bash - bash completion for chaoslab: commands, their options, scene files (*.ini) for run,
# precision and show, result files (*.h5) for dump, info, plot and animate, the datasets of the file
# after `dump FILE`, scene keys after --set (with the parameters.*, initial.* and effects.* of the
# scene on the line, else of spring_pendulum), and the values a key takes (methods, systems, choices).
# Every list comes from the binary (`chaoslab complete ...`, see `chaoslab man`), none is written here.
#
# Use: source this file (e.g. `. data/completion/chaoslab.bash`), or install it as
# share/bash-completion/completions/chaoslab. Plain bash is enough; bash-completion's _filedir is used
# for file names when it is loaded.

# The word list `chaoslab complete ARGS...` prints, one a line, into the array _chaoslab_list.
_chaoslab_ask()
{
    local IFS=$'\n'
    _chaoslab_list=($("$_chaoslab_prog" complete "$@" 2>/dev/null))
}

# Add to COMPREPLY the words of "$@" that start with $cur, without the part of $cur that bash
# treats as a separate word (up to the last character of COMP_WORDBREAKS, e.g. '=').
_chaoslab_offer()
{
    local w
    for w in "$@"; do
        if [[ $w == "$cur"* ]]; then
            COMPREPLY+=("${w#"$_chaoslab_cut"}")
        fi
    done
}

# Files matching the glob suffix $1 ("" for directories only) under $cur, and directories.
_chaoslab_files()
{
    if declare -F _filedir >/dev/null 2>&1; then
        if [[ -n $1 ]]; then _filedir "$1"; else _filedir -d; fi
        return
    fi
    compopt -o filenames 2>/dev/null
    local IFS=$'\n' f
    if [[ -n $1 ]]; then
        for f in $(compgen -f -X "!*.$1" -- "$cur"); do
            [[ -d $f ]] || COMPREPLY+=("$f")
        done
    fi
    for f in $(compgen -d -- "$cur"); do
        COMPREPLY+=("$f/")
    done
    [[ ${#COMPREPLY[@]} -gt 0 && ${COMPREPLY[*]} == */ ]] && compopt -o nospace 2>/dev/null
    return 0
}

# A comma-separated list of words from _chaoslab_list (',' is no word break): complete the item
# after the last comma.
_chaoslab_offer_list()
{
    local head="" w
    [[ $cur == *,* ]] && head=${cur%,*},
    local -a full=()
    for w in "${_chaoslab_list[@]}"; do
        full+=("$head$w")
    done
    _chaoslab_offer "${full[@]}"
}

# Complete $cur as the kind of value the placeholder $1 names (an operand or an option's value).
_chaoslab_value()
{
    local kind=$1 w
    case $kind in
    SCENE) _chaoslab_files ini ;;
    *.h5) _chaoslab_files h5 ;;
    *.gif) _chaoslab_files gif ;;
    DIR) _chaoslab_files "" ;;
    DATASET)
        [[ -n $_chaoslab_file ]] && _chaoslab_ask datasets "$_chaoslab_file" && _chaoslab_offer "${_chaoslab_list[@]}"
        ;;
    M,M,...)
        _chaoslab_ask methods
        _chaoslab_offer_list
        ;;
    C,C,...)
        _chaoslab_ask values integrator.controller
        _chaoslab_offer_list
        ;;
    GROUP.KEY=VALUE) # $2: what precedes the key in $cur ("--set=" or "")
        local pre=${2-} body=${cur#"${2-}"}
        local -a full=()
        if [[ $body == *=* ]]; then
            local key=${body%%=*} val=${body#*=} head=""
            [[ $val == *,* ]] && head=${val%,*},
            _chaoslab_ask values "$key" ${_chaoslab_scene:+"$_chaoslab_scene"}
            for w in "${_chaoslab_list[@]}"; do
                full+=("$pre$key=$head$w")
            done
            _chaoslab_offer "${full[@]}"
        else
            _chaoslab_ask keys ${_chaoslab_scene:+"$_chaoslab_scene"}
            for w in "${_chaoslab_list[@]}"; do
                full+=("$pre$w=")
            done
            _chaoslab_offer "${full[@]}"
            compopt -o nospace 2>/dev/null
        fi
        ;;
    esac
    return 0
}

_chaoslab()
{
    COMPREPLY=()
    local -a words=() _chaoslab_list=()
    local cur="" line
    if [[ -n ${COMP_LINE-} ]]; then
        # The line up to the cursor, split at blanks (not at '=' or ':' as COMP_WORDS is).
        line=${COMP_LINE:0:${COMP_POINT:-${#COMP_LINE}}}
        read -ra words <<<"$line"
        if [[ ${#words[@]} -gt 0 && $line != *[[:space:]] ]]; then
            cur=${words[${#words[@]}-1]}
            unset 'words[${#words[@]}-1]'
        fi
    else
        words=("${COMP_WORDS[@]:0:COMP_CWORD}")
        cur=${COMP_WORDS[COMP_CWORD]}
    fi
    # What bash replaces is $cur after its last word-break character.
    local breaks=${COMP_WORDBREAKS-$' \t\n"\'><=;|&(:'} _chaoslab_cut="" j
    for ((j = ${#cur} - 1; j >= 0; j--)); do
        if [[ $breaks == *"${cur:j:1}"* ]]; then
            _chaoslab_cut=${cur:0:j+1}
            break
        fi
    done
    local _chaoslab_prog=${words[0]:-chaoslab}
    _chaoslab_prog=${_chaoslab_prog/#\~/$HOME}
    command -v "$_chaoslab_prog" >/dev/null 2>&1 || _chaoslab_prog=chaoslab

    if [[ ${#words[@]} -le 1 ]]; then
        if [[ $cur == -* ]]; then
            _chaoslab_offer --help --version
        else
            _chaoslab_ask commands
            _chaoslab_offer "${_chaoslab_list[@]}"
        fi
        return 0
    fi
    local cmd=${words[1]} pending="" arg="" w i
    local -a operands=() kinds=()
    _chaoslab_ask operands "$cmd"
    kinds=("${_chaoslab_list[@]}")
    for ((i = 2; i < ${#words[@]}; i++)); do
        w=${words[i]}
        if [[ -n $pending ]]; then
            pending=""
        elif [[ $w == --*=* ]]; then
            :
        elif [[ $w == -?* ]]; then
            _chaoslab_ask argument "$cmd" "$w"
            if [[ ${#_chaoslab_list[@]} -gt 0 ]]; then
                pending=$w arg=${_chaoslab_list[0]}
            fi
        else
            operands+=("$w")
        fi
    done
    # The scene on the line gives the system keys; the first result file, the datasets.
    local _chaoslab_scene="" _chaoslab_file=""
    for ((i = 0; i < ${#operands[@]} && i < ${#kinds[@]}; i++)); do
        case ${kinds[i]} in
        SCENE) [[ -f ${operands[i]} ]] && _chaoslab_scene=${operands[i]} ;;
        *.h5) [[ -z $_chaoslab_file ]] && _chaoslab_file=${operands[i]} ;;
        esac
    done
    if [[ -n $pending ]]; then
        _chaoslab_value "$arg"
    elif [[ $cur == --set=* ]]; then
        _chaoslab_value GROUP.KEY=VALUE --set=
    elif [[ $cur == -* ]]; then
        _chaoslab_ask options "$cmd"
        _chaoslab_offer "${_chaoslab_list[@]}"
    elif [[ ${#operands[@]} -lt ${#kinds[@]} ]]; then
        _chaoslab_value "${kinds[${#operands[@]}]}"
    fi
    return 0
}

complete -F _chaoslab chaoslab
