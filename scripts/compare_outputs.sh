#!/usr/bin/env bash
# Runs two camruler binaries (before / after a change) on a fixed set of inputs and compares what
# they write, byte for byte: `stereo run` on a generated stereo sequence (scripts/
# make_stereo_sequence.py) and on ../shared/data/kitti_dev, `track` on fixed detections, `measure`
# and `locate` on a few ../shared photos. What is missing (../shared, the YOLO model) is skipped
# and said. The timings of `stereo run`'s summary line (fps, latency_ms) are left out of the
# comparison (and locate's time in ms); everything else must be identical.
#
#   scripts/compare_outputs.sh BEFORE_BINARY AFTER_BINARY [WORK_DIR]
#
# Exit status: 0 when every output is identical, 1 when any differs, 2 on usage.
set -u
if [ $# -lt 2 ]; then
  echo "usage: $0 BEFORE_BINARY AFTER_BINARY [WORK_DIR]" >&2
  exit 2
fi
before=$(realpath "$1")
after=$(realpath "$2")
root=$(cd "$(dirname "$0")/.." && pwd)
shared=$root/../shared
work=${3:-$(mktemp -d /tmp/camruler_compare.XXXXXX)}
mkdir -p "$work"
model=$shared/models/yolov8n-coco-opset12.onnx
same=0
different=0
skipped=0

# Timings vary from run to run: the stereo summary's fps and latency_ms, locate's "NNN ms" and
# its JSON's timings_ms object (on one line, or spread over lines by indented JSON).
strip_timings() {
  sed -E 's/"fps":[0-9.eE+-]+,?//; s/"latency_ms":\{[^}]*\},?//; s/"timings_ms": *\{[^}]*\},?//
    /"timings_ms": *\{/,/\}/d; s/[0-9]+(\.[0-9]+)? ms$/N ms/'
}

# compare NAME COMMAND...: runs COMMAND with {BIN} replaced by each binary and {OUT} by a file it
# may write; compares stdout, the exit status and the file.
compare() {
  local name=$1
  shift
  local side
  for side in before after; do
    local bin=$before
    [ $side = after ] && bin=$after
    local out=$work/$name.out  # the same name for both, since outputs may print it
    rm -f "$out" "$work/$name.$side.file"
    local args=()
    local a
    for a in "$@"; do
      a=${a//\{BIN\}/$bin}
      args+=("${a//\{OUT\}/$out}")
    done
    "${args[@]}" 2>"$work/$name.$side.stderr" | strip_timings >"$work/$name.$side.stdout"
    echo "exit ${PIPESTATUS[0]}" >>"$work/$name.$side.stdout"
    if [ -f "$out" ]; then
      strip_timings <"$out" >>"$work/$name.$side.stdout"
      mv "$out" "$work/$name.$side.file"
    fi
  done
  local lines
  lines=$(wc -l <"$work/$name.after.stdout")
  if cmp -s "$work/$name.before.stdout" "$work/$name.after.stdout"; then
    printf 'same       %-34s (%s lines)\n' "$name" "$lines"
    same=$((same + 1))
  else
    printf 'DIFFERENT  %-34s (diff %s)\n' "$name" "$work/$name.{before,after}.stdout"
    diff "$work/$name.before.stdout" "$work/$name.after.stdout" | head -6 | cut -c1-200
    different=$((different + 1))
  fi
}

skip() {
  printf 'skipped    %-34s (%s)\n' "$1" "$2"
  skipped=$((skipped + 1))
}

echo "before: $before"
echo "after:  $after"
echo "work:   $work"

# --- stereo run on a generated sequence ---
seq=$work/sequence
[ -d "$seq/left" ] || python3 "$root/scripts/make_stereo_sequence.py" "$seq"
pair=(--left "$seq/left" --right "$seq/right")
pinhole=(--focal 500 --baseline 60)
compare stereo_seq_patches {BIN} stereo run "${pair[@]}" --boxes "$seq/boxes_ids.txt" "${pinhole[@]}"
compare stereo_seq_box_paper {BIN} stereo run "${pair[@]}" --boxes "$seq/boxes_ids.txt" \
  "${pinhole[@]}" --method box --disparity paper --band 2 --min-score 0.6
compare stereo_seq_tracker_smooth {BIN} stereo run "${pair[@]}" --boxes "$seq/boxes_noids.txt" \
  "${pinhole[@]}" --smooth 3
compare stereo_seq_bytetrack {BIN} stereo run "${pair[@]}" --boxes "$seq/boxes_noids.txt" \
  "${pinhole[@]}" --tracker bytetrack --max-disparity 30
compare stereo_seq_no_tracker {BIN} stereo run "${pair[@]}" --boxes "$seq/boxes_noids.txt" \
  "${pinhole[@]}" --tracker none -o {OUT}
compare stereo_seq_sbs {BIN} stereo run --sbs "$seq/sbs" --boxes "$seq/boxes_ids.txt" \
  "${pinhole[@]}" --max-frames 4
compare stereo_seq_calib_rectified {BIN} stereo run "${pair[@]}" --boxes "$seq/boxes_ids.txt" \
  --calib "$seq/rig.yml"
compare stereo_seq_calib_raw {BIN} stereo run "${pair[@]}" --boxes "$seq/boxes_ids.txt" \
  --calib "$seq/rig.yml" --no-rectify
compare stereo_seq_bad_options {BIN} stereo run "${pair[@]}" --boxes "$seq/boxes_ids.txt" \
  --method nearest "${pinhole[@]}"
if [ -f "$model" ]; then
  compare stereo_seq_yolo_2workers {BIN} stereo run "${pair[@]}" --model "$model" "${pinhole[@]}" \
    --conf 0.05
else
  skip stereo_seq_yolo_2workers "no $model"
fi

# --- stereo collect, fit and calibrate ---
compare stereo_collect {BIN} stereo collect "${pair[@]}" --boxes "$seq/boxes_ids.txt" --id 7 \
  --distances 2400,2420,2440 --object 338x290 -o {OUT}
printf '%s\n' "distance_mm,disparity_px,box_width_px,box_height_px,object_width_mm,object_height_mm" \
  "500,82.1,240,180,200,150" "800,51.6,150.5,112.2,200,150" "1100,37.4,109.3,82.1,200,150" \
  "1400,29.5,86,64.4,200,150" "2000,20.7,60.1,45.2,200,150" >"$work/reference.csv"
compare stereo_fit_linear {BIN} stereo fit "$work/reference.csv" --type linear -o {OUT}
compare stereo_fit_mlp {BIN} stereo fit "$work/reference.csv" --epochs 300 -o {OUT}
opencv_list=/usr/share/doc/opencv-doc/examples/data/stereo_calib.xml
if [ -f "$opencv_list" ]; then
  compare stereo_calibrate_list {BIN} stereo calibrate --list "$opencv_list" --json -o {OUT}
else
  skip stereo_calibrate_list "no $opencv_list (apt-get install opencv-doc)"
fi

# --- stereo run on KITTI frames ---
kitti=$shared/data/kitti_dev
if [ -d "$kitti/image_2" ]; then
  # The labels' boxes as MOT lines, frames numbered from 1 in file order.
  n=0
  : >"$work/kitti_boxes.txt"
  for label in "$kitti"/label_2/*.txt; do
    n=$((n + 1))
    awk -v f=$n '$1 != "DontCare" { printf "%d,%d,%.2f,%.2f,%.2f,%.2f,1,-1,-1,-1\n", f, NR, $5, $6, $7 - $5, $8 - $6 }' \
      "$label" >>"$work/kitti_boxes.txt"
  done
  kpair=(--left "$kitti/image_2/*.jpg" --right "$kitti/image_3/*.jpg")
  kpin=(--focal 721.5377 --baseline 532.7 --tracker none)
  compare stereo_kitti_patches {BIN} stereo run "${kpair[@]}" --boxes "$work/kitti_boxes.txt" "${kpin[@]}"
  compare stereo_kitti_box {BIN} stereo run "${kpair[@]}" --boxes "$work/kitti_boxes.txt" "${kpin[@]}" \
    --method box
  if [ -f "$model" ]; then
    compare stereo_kitti_yolo_every2 {BIN} stereo run "${kpair[@]}" --model "$model" \
      --focal 721.5377 --baseline 532.7 --detect-every 2 --max-frames 8 --smooth 4
    compare stereo_kitti_yolo_1worker {BIN} stereo run "${kpair[@]}" --model "$model" \
      --focal 721.5377 --baseline 532.7 --detect-workers 1 --max-frames 5 --square
  else
    skip stereo_kitti_yolo "no $model"
  fi
else
  skip stereo_kitti "no $kitti"
fi

# --- track on fixed detections ---
compare track_botsort {BIN} track --detections "$seq/boxes_noids.txt" --tracker botsort -o -
compare track_bytetrack {BIN} track --detections "$seq/boxes_noids.txt" --tracker bytetrack -o -
if [ -f "$work/kitti_boxes.txt" ]; then
  sed 's/^\([0-9]*\),[0-9]*,/\1,-1,/' "$work/kitti_boxes.txt" >"$work/kitti_detections.txt"
  compare track_kitti_bytetrack {BIN} track --detections "$work/kitti_detections.txt" \
    --tracker bytetrack -o -
fi

# --- measure and locate (their behaviour may change on purpose; compared for later) ---
mono=$shared/data/mono_dev
if [ -d "$mono/easy" ]; then
  for photo in "$mono/easy/0000.jpg" "$mono/easy/0005.jpg" "$mono/hard/0003.jpg"; do
    [ -f "$photo" ] || continue
    name=measure_$(basename "$(dirname "$photo")")_$(basename "$photo" .jpg)
    compare "$name" {BIN} measure "$photo" --json {OUT}
  done
else
  skip measure "no $mono"
fi
plane=$shared/data/plane_dev
if [ -f "$plane/0000.jpg" ]; then
  for cell in 0000 0003; do
    compare "locate_plane_$cell" {BIN} locate "$plane/$cell.jpg" --board 10x7 --square 20 \
      --background "$plane/${cell}_empty.jpg" --json {OUT}
  done
else
  skip locate "no $plane"
fi

echo "identical: $same, different: $different, skipped: $skipped"
[ $different -eq 0 ]
