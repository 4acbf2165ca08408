#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs one fuzz target for a bounded number of executions from a fresh copy of its seed corpus and prints
# libFuzzer's final line (executions, coverage). A crash, leak or violated property fails the test and
# leaves the input in the work directory (crash-*), to replay with: <fuzzer> <that file>.
# Usage: run_fuzz.sh <fuzzer> <runs> <work dir> <seed writer> <seed set> <scenario dir>
set -euo pipefail
fuzzer=$1 runs=$2 work=$3 seeder=$4 set=$5 scenarios=$6
rm -rf "$work"
mkdir -p "$work"/seeds/{frames,app,step,scenario} "$work/corpus"
"$seeder" "$work/seeds" "$scenarios"/*.json
cd "$work"
# -seed=1: the same executions every run; -max_len fits the largest seed; the corpus grows in corpus/.
"$fuzzer" -runs="$runs" -seed=1 -max_len=4096 -timeout=10 -print_final_stats=1 corpus "seeds/$set" 2> log.txt || {
  tail -n 40 log.txt
  exit 1
}
grep -E "^(#[0-9]+.*DONE|Done|stat::number_of_executed_units|stat::peak_rss_mb)" log.txt || tail -n 3 log.txt
grep -E "cov: [0-9]+" log.txt | tail -n 1
