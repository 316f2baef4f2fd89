#!/bin/sh
# mutate_check.sh [LOG] - the test command for /work/shared/tools/mutate with tests/mutations.txt:
# incremental build, then the ctest suite without the long cases
# Prints the first FAIL line of each
# failed test with the test's name, so mutate's summary names the test that caught a mutation;
# with LOG, appends them there too (one "== run" block per call). Exit status: ctest's.
#   usage (from the repository root): /work/shared/tools/mutate tests/mutations.txt 'sh tests/mutate_check.sh /tmp/mut.log'
log=${1:-/dev/null}
echo "== run" >> "$log"
cmake --build build -j2 > build/mutate_build.log 2>&1 || { echo "FAIL: build: $(grep -m1 error build/mutate_build.log)" | tee -a "$log"; exit 1; }
ctest --test-dir build -j2 --output-on-failure -E 'long' > build/mutate_ctest.log 2>&1
rc=$?
awk '/Test +#[0-9]+: /{name=$4; seen=0} /FAIL:/ && !seen {print "FAIL in " name ": " $0; seen=1}' build/mutate_ctest.log | tee -a "$log"
exit $rc
