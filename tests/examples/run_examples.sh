#!/bin/sh
# End-to-end run of the three example binaries on a generated LineMOD-layout BOP dataset with
# an untrained model: exit codes and messages for good and bad input.
# usage: run_examples.sh GAML MAKE_MODEL LINEMOD_FEWSHOT PCL_PIPELINE BATCH_CLOUDS WORK_DIR
set -u
GAML=$1 MAKE_MODEL=$2 LINEMOD=$3 PIPELINE=$4 BATCH=$5 WORK=$6
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
failures=0
# expect CODE PATTERN CMD...: runs CMD, checks its exit code and that PATTERN is in its output.
expect() {
  code=$1 pattern=$2
  shift 2
  "$@" >"$WORK/out.txt" 2>&1
  got=$?
  if [ "$got" -ne "$code" ] || ! grep -q -- "$pattern" "$WORK/out.txt"; then
    echo "FAIL (exit $got, expected $code, pattern '$pattern'): $*"
    cat "$WORK/out.txt"
    failures=$((failures + 1))
  else
    echo "ok (exit $got): $*"
  fi
}

D=$WORK/lm M=$WORK/untrained.model
"$GAML" synth --preset toy --categories mug,laptop --objects-per-category 1 --images-per-object 4 \
  --split test --out "$D" >/dev/null || exit 1
cp -r "$D/test" "$D/train" && "$MAKE_MODEL" "$M" || exit 1

# linemod_fewshot
expect 0 "| 1 | mug | " "$LINEMOD" --data "$D" --objects 1,2 --views 2 --max-targets 1 --gt-seg --model "$M"
expect 0 "| 2 | laptop | " "$LINEMOD" --data "$D" --objects 2 --views 2 --gt-seg --model "$M" --out "$WORK/t.md"
grep -q "| mean |" "$WORK/t.md" || { echo "FAIL: --out table"; failures=$((failures + 1)); }
expect 1 "no_such_lm: no such dataset folder" "$LINEMOD" --data "$WORK/no_such_lm" --model "$M"
expect 1 "no object 13 (objects: 1,2)" "$LINEMOD" --data "$D" --model "$M"
expect 1 "absent.model" "$LINEMOD" --data "$D" --objects 1 --model "$WORK/absent.model"
expect 2 "unknown option --bogus" "$LINEMOD" --bogus
expect 2 "--data is required" "$LINEMOD"
expect 2 "expects an integer" "$LINEMOD" --data "$D" --views many

# pcl_pipeline: an untrained model may or may not find the object (0 or 3), never crash.
"$PIPELINE" --data "$D" --object 1 --image 0 --views 2 --gt-seg --model "$M" >"$WORK/out.txt" 2>&1
got=$?
if [ "$got" -eq 0 ] && grep -q "GAML + ICP pose" "$WORK/out.txt"; then echo "ok (exit 0): pcl_pipeline"
elif [ "$got" -eq 3 ] && grep -q "not found" "$WORK/out.txt"; then echo "ok (exit 3, not found): pcl_pipeline"
else echo "FAIL (exit $got): pcl_pipeline"; cat "$WORK/out.txt"; failures=$((failures + 1)); fi
expect 1 "no image 99" "$PIPELINE" --data "$D" --object 1 --image 99 --views 2 --model "$M"
expect 1 "no object 5" "$PIPELINE" --data "$D" --object 5 --image 0 --views 2 --model "$M"
expect 2 "--object is required" "$PIPELINE" --data "$D" --image 0

# batch_clouds: demo folder, batch, then a broken file makes the batch exit 1 naming it.
expect 0 "wrote 3 organized PCD files" "$BATCH" --make-demo-folder "$WORK/clouds" --data "$D" --max-images 3
expect 0 "3 files: " "$BATCH" --input "$WORK/clouds" --data "$D" --object 1 --views 2 --model "$M" --out "$WORK/r.csv"
head -1 "$WORK/r.csv" | grep -q "^scene_id,im_id,obj_id,score,R,t,time" || { echo "FAIL: CSV header"; failures=$((failures + 1)); }
"$GAML" register --data "$D" --object 2 --views 2 --out "$WORK/o2.emb" --model "$M" >/dev/null || exit 1
expect 0 "3 files: " "$BATCH" --input "$WORK/clouds" --embedding "$WORK/o2.emb" --model "$M" --out "$WORK/r2.csv"
rows=$(($(wc -l <"$WORK/r2.csv") - 1))
grep -q "3 files: $rows found" "$WORK/out.txt" || { echo "FAIL: CSV rows ($rows) != found count"; failures=$((failures + 1)); }
expect 2 "pcl_pipeline: --object is required" "$PIPELINE" --data "$D" --image 0 --embedding "$WORK/o2.emb"
echo "not a pcd" >"$WORK/clouds/broken.pcd"
expect 1 "broken.pcd" "$BATCH" --input "$WORK/clouds" --data "$D" --object 1 --views 2 --model "$M" --out "$WORK/r.csv"
expect 2 "either as --embedding or as --data with --object" "$BATCH" --input "$WORK/clouds"

[ "$failures" -eq 0 ] && echo "all example checks passed" && rm -rf "$WORK"
exit "$failures"
