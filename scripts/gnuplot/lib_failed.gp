# lib_failed.gp - the members of a sweep that failed (sweep.on_failure = record): /failures lists them (their
# swept values, member index, the time reached) and no other dataset has their rows. Loaded by the scripts that
# draw a sweep, after lib.gp and with file set:
#   load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp"
# It sets nfail (how many; 0 without /failures), failgrey (their colour), FAILX[1 .. nfail] (the first swept
# key's value of each), failnote ("" or a title line: how many failed and how the figure shows them), failtitle
# (the key entry of their marks, "" when none failed: `title failtitle` then adds none); and when failmarks = 1
# was set before loading it, a grey vertical line at each failed member's value (arrows 9001, ...), over
# every plot that follows (the figures whose x axis is the swept key), the x range widened to hold them (a failed
# member at an end of the sweep has no data point there to autoscale to).

nfail = nfailed(file)
failgrey = "#a0a0a0"
array FAILX[nfail > 0 ? nfail : 1]
if (nfail > 0) {
    stats dsrc(file, "/failures") using (FAILX[int($0) + 1] = $1, 0) nooutput
}
_members = int(num(attr(file, "members")))
failtitle = nfail > 0 ? sprintf("failed member (%d of %d): no value", nfail, _members) : ""
failnote = nfail > 0 ? sprintf("%d of the %d members failed (sweep.on\\_failure = record): %s", nfail, _members, \
                               exists("failmarks") && failmarks ? "grey lines, no value" : "not drawn") : ""
if (nfail > 0 && exists("failmarks") && failmarks) {
    _fmin = FAILX[1]; _fmax = FAILX[1]
    do for [_i = 1:nfail] {
        set arrow (9000 + _i) from FAILX[_i], graph 0 to FAILX[_i], graph 1 nohead lc rgb failgrey lw 2 back
        _fmin = FAILX[_i] < _fmin ? FAILX[_i] : _fmin; _fmax = FAILX[_i] > _fmax ? FAILX[_i] : _fmax
    }
    set xrange [*<_fmin:_fmax<*]
}
