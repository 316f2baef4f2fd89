# lib.gp - the helpers every chaoslab gnuplot script uses: quoting, reading HDF5 attributes and
# dataset columns through `chaoslab info` / `chaoslab dump`, number formatting for titles and labels.
#
# Loaded by each scripts/gnuplot/*.gp from its own directory, so that a script runs from any current
# directory (gnuplot 5.4 sets ARG0 to the script's path):
#   _dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
#   load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
# It only defines functions (no settings, no output); they read the variable cl (the chaoslab
# executable), which the script sets before calling them. Names beginning with _ are scratch.
# Every script first checks that cl runs, before it reads anything through it:
#   _m = clbroken("NAME.gp"); if (_m ne "") { print _m; exit status 1 }

# s as one word for /bin/sh, in single quotes (a ' inside written '\''): file names and every text
# read from a result file reach the shell only through q()
_sq(s) = (_p = strstrt(s, "'")) ? s[1:_p - 1] . "'\\''" . _sq(s[_p + 1:]) : s
q(s) = "'" . _sq(s) . "'"
# "" when cl runs as the chaoslab binary (its --version line starts with "chaoslab "), else the message
# for script: without this check every reader below returns "" and the script blames the file
clbroken(script) = (_v = system(q(cl) . " --version 2>/dev/null | head -n 1"), strstrt(_v, "chaoslab ") == 1 ? "" : \
                   sprintf("%s: cannot run the chaoslab binary '%s' (set cl='path/to/chaoslab')", script, cl))
attr(f, a) = system(q(cl) . " info " . q(f) . " --attr " . q(a) . " 2>/dev/null")
esc(s) = (_p = strstrt(s, "_")) ? s[1:_p - 1] . "\\_" . esc(s[_p + 1:]) : s
isnan(x) = (x != x)
# gnuplot 5.4 reads "1e-10" (no decimal point) as 1 plus trailing garbage: insert ".0" first
num(s) = (_k = strstrt(s, "e"), _k > 1 && !strstrt(s, ".") && s ne "none" ? real(s[1:_k - 1] . ".0" . s[_k:]) : real(s))
_e(x) = floor(log10(abs(x)) + 1e-12)
_m(x) = abs(x) / 10.0**_e(x)
sci(x) = isnan(x) ? "n/a" : (x == 0 ? "0" : (sprintf("%.1f", _m(x)) eq "10.0" ? \
         sprintf("1.0×10^{%d}", _e(x) + 1) : sprintf("%.1f×10^{%d}", _m(x), _e(x))))
nice(x) = isnan(x) ? "n/a" : (x > 0 && abs(_m(x) - 1) < 1e-9 ? sprintf("1e%d", _e(x)) : sprintf("%g", x))
mname(f) = (_a = attr(f, "method_alias"), _a ne "" ? _a : attr(f, "method"))
colof(h, name) = (_c = 0, sum [_j = 2:words(h)] (word(h, _j) eq name ? (_c = _j - 1, 0) : 0), _c)
# a wall time in ms with three significant digits or so: "0.52 ms", "12.3 ms", "456 ms"
fmtms(x) = x >= 100 ? sprintf("%.0f ms", x) : x >= 10 ? sprintf("%.1f ms", x) : sprintf("%.2f ms", x)

# s broken at spaces into lines of at most n characters (a word longer than n on a line of its own), joined by j:
# "\n", or "}\n{/:Bold " inside an enhanced-text group (which does not span lines). A title line wider than the
# canvas is clipped at both sides; n is the canvas width over the font's mean character width. (UTF-8: with
# `set encoding utf8` first, strlen and s[i:j] count characters.)
_lsp(s, n) = n < 1 ? 0 : s[n:n] eq " " ? n : _lsp(s, n - 1)
wrap(s, n, j) = strlen(s) <= n ? s : (_w = _lsp(s, n), _w > 1 ? s[1:_w - 1] . j . wrap(s[_w + 1:], n, j) : \
                (_w = strstrt(s, " "), _w ? s[1:_w - 1] . j . wrap(s[_w + 1:], n, j) : s))

# ---- units ----
# `chaoslab info` prints a dataset's units as "    units:   U1 U2 ...", one word per column, a
# space inside a unit written as "·" (the unit "N m s/rad" is the word "N·m·s/rad"). unspace(w)
# gives the unit back; unitn(u, c) is the unit of column c (1 = the first) of such a line u.
# An element printed as "-" is an empty unit (unknown: systems written in a scene without [units]).
unspace(w) = w eq "-" ? "" : (_p = strstrt(w, "·")) ? w[1:_p - 1] . " " . unspace(w[_p + strlen("·"):]) : w
# an axis label "NAME (UNIT)", or NAME alone when the unit is unknown or 1 (a dimensionless quantity)
ulab(n, u) = u eq "" || u eq "1" ? n : sprintf("%s (%s)", n, u)
# a unit after a number: " UNIT", "" when it is unknown or 1 ("x(0) = 2.5", not "x(0) = 2.5 1")
usuf(u) = u eq "" || u eq "1" ? "" : " " . u
unitn(u, c) = c > 0 ? unspace(word(u, c + 1)) : ""
# the units line of dataset d
dunits(f, d) = system(q(cl) . " info " . q(f) . " 2>/dev/null | awk -v d=" . q(d) . \
                      " '$1 == d { f = 1 } f && $1 == \"units:\" { print; exit }'")

# ---- /trajectory ----
header(f) = system(q(cl) . " dump " . q(f) . " /trajectory 2>/dev/null | head -n 1")
units(f) = dunits(f, "/trajectory")
src(f) = "< " . q(cl) . " dump " . q(f) . " /trajectory"
# the time unit of /trajectory: of its column t, else of its first column (a system whose independent
# variable has another name); " s", "" for a dimensionless system, " s" for a file without /trajectory
tunit(f) = (_u = unitof(f, "/trajectory", "t"), _u = _u ne "" ? _u : unitn(units(f), 1), \
            _u eq "1" ? "" : _u eq "" ? " s" : " " . _u)
# the step control of a run: "rtol = 1e-10, atol = 1e-10", or "dt = 0.001 s" for fixed steps
tol(f) = attr(f, "step_mode") eq "fixed" ? sprintf("dt = %g%s", num(attr(f, "dt")), tunit(f)) : \
         sprintf("rtol = %s, atol = %s", nice(num(attr(f, "rtol"))), nice(num(attr(f, "atol"))))
# how the outputs were made (adaptive steps): "interpolated" between steps, or "exact" (a step ends on each)
outmode(f) = (_o = attr(f, "outputs"), strstrt(_o, "interpolated") == 1 ? "interpolated" : strstrt(_o, "exact") == 1 ? "exact" : "")
# accuracy of the run for titles: max |dE/E0| (or |dE| when E0 = 0), "" for a system without energy
# Where no effect does work the energy error is the accuracy; where one does (damping, drive),
# E - E0 is physics and the balance |E - E0 - W| is the error (root attributes of any result).
_de(f, a) = (_x = num(attr(f, a)), num(attr(f, "energy_initial")) == 0 ? sprintf("|ΔE| = %s J", sci(_x)) : \
            sprintf("|ΔE/E_0| = %s", sci(_x)))
eacc(f) = attr(f, "max_energy_error") ne "" ? "max " . _de(f, "max_energy_error") : \
          attr(f, "max_energy_balance_error") ne "" ? \
              sprintf("max |E-E_0-W| = %s J (effects do work: max %s)", \
                      sci(num(attr(f, "max_energy_balance_error"))), _de(f, "max_energy_change")) : \
          attr(f, "max_energy_change") ne "" ? \
              sprintf("energy change max %s (effects do work; no error measure without output.work)", \
                      _de(f, "max_energy_change")) : ""
accuracy(f, h) = eacc(f)
notstate(w) = (w eq "work" || w eq "energy" || w eq "energy_rel_error" || w eq "energy_abs_error" || \
               w eq "energy_rel_change" || w eq "energy_abs_change" || w eq "energy_balance_error")

# ---- angles ----
# wrap: the names of the columns that are angles, separated by spaces, which a figure shows wrapped to
# (-pi, pi] where they wind more than one turn; `chaoslab plot` passes a dataset's attribute angle_columns
# ("" when the run had output.wrap_angles = off; by hand: wrap='theta1 theta2'). The datasets hold them as
# integrated, /section and /bifurcation wrapped with output.wrap_angles = on (attribute wrapped_columns).
wrapped(n) = exists("wrap") ? (sum [_j = 1:words(wrap)] (word(wrap, _j) eq n ? 1 : 0)) > 0 : 0
# v wrapped to (-pi, pi], as chaoslab writes /section and /bifurcation: v itself when it is inside
wrapto(v) = v - 2 * pi * ceil((v - pi) / (2 * pi))
# for lines: v wrapped, or NaN (a break in the line, not a stroke across the plot) where it jumps by more
# than pi from the last value (it passed +-pi); _lx and _ly hold the last x and y: NaN before each plot
_lx = NaN; _ly = NaN
wrapx(v) = (_wv = wrapto(v), _wj = abs(_wv - _lx) > pi, _lx = _wv, _wj ? NaN : _wv)
wrapy(v) = (_wv = wrapto(v), _wj = abs(_wv - _ly) > pi, _ly = _wv, _wj ? NaN : _wv)

# ---- any dataset, and the configuration ----
# a key of the resolved configuration (root attribute "config"), without its unit comment
cfg(f, k) = system(q(cl) . " info " . q(f) . " --attr config 2>/dev/null | awk -v k=" . q(k) . \
            " 'index($0, k \" = \") == 1 { v = substr($0, length(k) + 4); sub(/ *#.*/, \"\", v); print v; exit }'")
# an attribute of dataset d ("" without it)
dattr(f, d, a) = attr(f, d . "/" . a)
# the trust horizon of a verified run (root attribute trust_horizon, verify.on), NaN when there is none:
# the figures shade or grey out what lies past it
horizon(f) = (_hz = attr(f, "trust_horizon"), _hz eq "" ? NaN : real(_hz))
dheader(f, d) = system(q(cl) . " dump " . q(f) . " " . q(d) . " 2>/dev/null | head -n 1")
dsrc(f, d) = "< " . q(cl) . " dump " . q(f) . " " . q(d)
# the number of rows of dataset d (0 without it); norows(script, f, d): "" when d has rows, else the message of a
# script that refuses to draw nothing (a run stopped, or every member failed, before a row was written)
drows(f, d) = int(real(system(q(cl) . " dump " . q(f) . " " . q(d) . " 2>/dev/null | grep -vc '^#'")))
norows(s, f, d) = drows(f, d) > 0 ? "" : sprintf("%s: %s of %s has no rows (the run stopped, or every member " . \
                  "failed, before one was written): nothing to draw", s, d, f)
# alias and order of a method from `chaoslab list` (the table's name, alias, engine, order columns)
listcol(name, c) = system(q(cl) . " list 2>/dev/null | awk -v n=" . q(name) . " '($1 == n || $2 == n) && $7 ~ /^(fixed|both|adaptive)$/ { print $" . c . "; exit }'")
greek(n) = n eq "gamma" ? "γ" : n eq "theta" ? "θ" : n eq "gamma_dot" ? "dγ/dt" : n eq "theta_dot" ? "dθ/dt" : \
           n eq "phi" ? "φ" : n eq "phi_dot" ? "dφ/dt" : esc(n)
# initial.gamma -> γ(0)
keyname(k) = strstrt(k, "initial.") == 1 ? greek(k[9:]) . "(0)" : esc(k)
# the unit of column n of dataset d ("" without such a column)
unitof(f, d, n) = unitn(dunits(f, d), colof(dheader(f, d), n))

# ---- failed sweep members (sweep.on_failure = record): /failures lists them, no other dataset has their rows ----
# how many (0 for a file without /failures); the figures of a sweep load lib_failed.gp, which marks them
# failline(sz): lib_failed.gp's failnote as one more title line at the scale sz of the lines above it ("" when none
# failed): a line of its own, as an enhanced-text group does not span lines
failline(sz) = failnote eq "" ? "" : sprintf("\n{/*%s %s}", sz, failnote)
nfailed(f) = int(real(system(q(cl) . " dump " . q(f) . " /failures 2>/dev/null | grep -vc '^#'")))
# dataset d of a one-key sweep (one row per member, nc columns) with a row "VALUE NaN NaN ..." in member order for
# each failed member (/failures: VALUE member ...): a line drawn through the rows breaks there, not joining the
# members on either side over a value the file does not have
_mawk = "BEGIN { k = 0; nf = 0 } /^#rows/ { p = 1; next } /^#/ { if (p) print; next } " . \
        "!p { fx[$2] = $1; nf++; next } { r[k++] = $0 } " . \
        "END { j = 0; for (m = 0; m < k + nf; m++) if (m in fx) { s = fx[m]; for (i = 2; i <= nc; i++) s = s \" NaN\"; " . \
        "print s } else print r[j++] }"
msrc(f, d, nc) = sprintf("< { %s dump %s /failures 2>/dev/null; echo '#rows'; %s dump %s %s; } | awk -v nc=%d '%s'", \
                         q(cl), q(f), q(cl), q(f), q(d), nc, _mawk)

# ---- a file whose run stopped before its end (root attribute complete = 0: OUT.incomplete.h5) ----
# Every figure of such a file says so, in red at the top left corner of the canvas: each script runs
#   eval incmark(file)
# before it plots (a label, 9999, that no script unsets). incnote(f) is "" for a complete file.
incnote(f) = attr(f, "complete") eq "0" ? "INCOMPLETE FILE (complete = 0): the run stopped before its end; " . \
             "only what it wrote is drawn" : ""
incmark(f) = incnote(f) eq "" ? "" : "set label 9999 \"" . incnote(f) . "\" at screen 0.004, screen 0.994 left " . \
             "front noenhanced textcolor rgb \"#d62728\" font \"sans,9\""
