#!/usr/bin/env bash
# The speed comparison of issue 5, side by side in one run on this machine: the reference scene
# (tests/bench/reference.toml: 2000 dots, square -> disk -> disk, 4 s, libx264 crf 23 preset
# medium yuv420p) rendered by warpreel, encoded by ffmpeg alone from warpreel's y4m (the floor),
# and drawn by matplotlib (tests/bench/matplotlib_reference.py); then the issue's other targets.
#
#   tests/bench/compare.sh                  # WARPREEL=path/to/warpreel to pick the binary
#   RUNS=5 tests/bench/compare.sh           # timed runs per command (default 3)
#   QUICK=1 tests/bench/compare.sh          # 480p only, no 40 s memory run, no lookahead table
#   SCENES="cosine_hemisphere ggx" tests/bench/compare.sh   # only these of the every-scene table
#   SCENES_ONLY=1 tests/bench/compare.sh    # the every-scene table alone
#
# Needs hyperfine, ffmpeg and GNU time (/usr/bin/time); python3-matplotlib for the matplotlib
# rows. Manim CE is not installable here (not in Debian, no PyPI): its numbers are the issue's.
# Wall times mean little on a busy machine: the load average is printed before and after, and the
# commands that are compared with each other run in turn, round after round (after one round of
# warm-up), so that a machine whose speed drifts from minute to minute slows all of them alike;
# hyperfine runs each command's runs in a block, which turned the same ratio into 0.96 in one run
# and 1.41 in another. Beside each ratio of means, the median of the rounds' own ratios: one round
# in a slow stretch of the machine moves a mean of 5 by up to 10%, the median hardly.
# The floor and matplotlib run as warpreel does, with transparent huge pages off (warpreel turns
# them off for itself, src/app/memory.cpp): on a VM whose host takes free memory back, a huge
# page's first touch costs up to 20 times a small page's, and x264 asks for huge pages, so ffmpeg
# as installed pays seconds in one round and nothing in the next, by what ran before it. It is
# measured too, for the reference scene ("ffmpeg, THP on"), as a user would see it.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
W=${WARPREEL:-}
if [[ -z $W ]]; then
  for candidate in "$root/build-bench/warpreel" "$root/build/warpreel" "$(command -v warpreel || true)"; do
    if [[ -n $candidate && -x $candidate ]]; then W=$candidate && break; fi
  done
fi
[[ -x $W ]] || { echo "compare.sh: no warpreel binary; set WARPREEL=path" >&2; exit 2; }
for tool in hyperfine ffmpeg /usr/bin/time; do
  command -v "$tool" > /dev/null || { echo "compare.sh: $tool is needed" >&2; exit 2; }
done
RUNS=${RUNS:-3}
QUICK=${QUICK:-0}
SCENES_ONLY=${SCENES_ONLY:-0}
PY=""
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c 'import matplotlib, numpy' 2> /dev/null; then PY=$candidate && break; fi
done

scene="$here/reference.toml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
x264=(-c:v libx264 -crf 23 -preset medium -pix_fmt yuv420p)

# thp-off CMD...: CMD with transparent huge pages off (prctl PR_SET_THP_DISABLE = 41, inherited
# by its children), by perl's syscall: ~2 ms of start-up more than CMD alone
case $(uname -m) in
  x86_64) prctl=157 ;;
  aarch64 | riscv64 | loongarch64) prctl=167 ;;
  *) prctl="" ;;
esac
off=()
if [[ -n $prctl ]] && command -v perl > /dev/null; then
  cat > "$work/thp-off" << EOF
#!/usr/bin/env perl
syscall($prctl, 41, 1, 0, 0, 0) == 0 or die "thp-off: prctl: \$!\n";
exec { \$ARGV[0] } @ARGV or die "thp-off: \$ARGV[0]: \$!\n";
EOF
  chmod +x "$work/thp-off"
  "$work/thp-off" true && off=("$work/thp-off")
fi

echo "compare.sh  $(date '+%Y-%m-%d %H:%M:%S %Z')"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "transparent huge pages: $(cat /sys/kernel/mm/transparent_hugepage/enabled 2> /dev/null || echo unknown);" \
  "floor and matplotlib: $([[ -n ${off[*]} ]] && echo "off, as for warpreel" || echo "as installed (perl cannot turn them off here)")"
echo "tools: $("$W" --version), $(ffmpeg -version | head -1 | cut -d' ' -f1-3), $(hyperfine --version)," \
  "matplotlib $([[ -n $PY ]] && $PY -c 'import matplotlib; print(matplotlib.__version__)' || echo "not installed")"
echo

# mean and stddev (s) of a hyperfine CSV row: "1.234 0.056"
stat_of() { awk -F, -v name="$2" '$1 == name { printf "%.3f %.3f", $2, $3 }' "$1"; }
# peak resident memory (MB) of one run: GNU time's %M is the largest of the process and its children
peak_of() { /usr/bin/time -f '%M' -o "$work/mem" "$@" > /dev/null 2>&1 && awk '{ printf "%.0f", $1 / 1024 }' "$work/mem"; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
met() { awk -v a="$1" -v b="$2" 'BEGIN { print (a <= b ? "yes" : "NO") }'; }
# median over the rounds of CSV of A's time / B's time in the same round: a round that hit a slow
# stretch of the machine (both commands slower, or one of them far slower) moves it less than it
# moves the ratio of the means
round_ratio() {
  awk -v a="$2" -v b="$3" '$1 == a { for (i = 2; i <= NF; ++i) x[i] = $i; n = NF }
    $1 == b { for (i = 2; i <= NF; ++i) y[i] = $i }
    END { m = 0; for (i = 2; i <= n; ++i) r[++m] = x[i] / y[i]
      for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (r[j] < r[i]) { t = r[i]; r[i] = r[j]; r[j] = t }
      printf "%.2f", (m % 2 ? r[(m + 1) / 2] : (r[m / 2] + r[m / 2 + 1]) / 2) }' "$1.rounds"
}
rows=()
dots_rows=()

# interleaved CSV NAME CMD [NAME CMD ...]: RUNS rounds of every command in turn after a warm-up
# round; writes "name,mean,sd" (s) to CSV, as hyperfine's --export-csv does, and prints them.
interleaved() {
  local csv=$1 round i t0 t1
  shift
  local -a names=() cmds=()
  while (($#)); do names+=("$1") cmds+=("$2") && shift 2; done
  local -A times=()
  for ((round = 0; round <= RUNS; ++round)); do
    for i in "${!names[@]}"; do
      t0=$(date +%s.%N)
      bash -c "${cmds[$i]}" > /dev/null 2>&1 || { echo "compare.sh: failed: ${cmds[$i]}" >&2 && exit 1; }
      t1=$(date +%s.%N)
      ((round == 0)) || times[${names[$i]}]+="$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }') "
    done
  done
  for i in "${!names[@]}"; do echo "${names[$i]} ${times[${names[$i]}]}"; done > "$csv.rounds"
  awk '{
    n = NF - 1; s = 0; for (i = 2; i <= NF; ++i) s += $i; m = s / n
    v = 0; for (i = 2; i <= NF; ++i) v += ($i - m) ^ 2
    printf "%s,%.4f,%.4f\n", $1, m, (n > 1 ? sqrt(v / (n - 1)) : 0) }' "$csv.rounds" > "$csv"
  awk -F, '{ printf "  %-12s %.3f ± %.3f s\n", $1 ":", $2, $3 }' "$csv"
}
row() { rows+=("$(printf '%-44s %10s %10s %8s  %-22s %s' "$@")"); }

# 1. The reference scene against the peers ------------------------------------------------------
sizes=("draft 854x480 15")
[[ $QUICK == 1 ]] || sizes+=("final 1920x1080 60")
[[ $SCENES_ONLY == 1 ]] && sizes=()
declare -A ours floor installed peer mem_ours mem_floor mem_peer
for entry in "${sizes[@]}"; do
  read -r quality size fps <<< "$entry"
  "$W" render "$scene" --quality "$quality" -o "$work/ref_$quality.y4m" --quiet
  commands=(warpreel "$W render $scene --quality $quality -o $work/w.mp4 --quiet"
            floor "${off[*]} ffmpeg -y -loglevel error -i $work/ref_$quality.y4m ${x264[*]} $work/f.mp4")
  [[ -n ${off[*]} ]] &&
    commands+=(installed "ffmpeg -y -loglevel error -i $work/ref_$quality.y4m ${x264[*]} $work/f.mp4")
  [[ -n $PY ]] &&
    commands+=(matplotlib "${off[*]} $PY $here/matplotlib_reference.py --size $size --fps $fps -o $work/m.mp4")
  echo "== reference scene, $size at $fps fps ($RUNS interleaved rounds)"
  interleaved "$work/ref_$quality.csv" "${commands[@]}"
  ours[$quality]=$(stat_of "$work/ref_$quality.csv" warpreel)
  floor[$quality]=$(stat_of "$work/ref_$quality.csv" floor)
  installed[$quality]=$(stat_of "$work/ref_$quality.csv" installed)
  mem_ours[$quality]=$(peak_of "$W" render "$scene" --quality "$quality" -o "$work/w.mp4" --quiet)
  mem_floor[$quality]=$(peak_of "${off[@]}" ffmpeg -y -loglevel error -i "$work/ref_$quality.y4m" "${x264[@]}" "$work/f.mp4")
  if [[ -n $PY ]]; then
    peer[$quality]=$(stat_of "$work/ref_$quality.csv" matplotlib)
    mem_peer[$quality]=$(peak_of "${off[@]}" "$PY" "$here/matplotlib_reference.py" --size "$size" --fps "$fps" -o "$work/m.mp4")
  fi
  rm -f "$work/ref_$quality.y4m"
done

# 2. 10k dots at 1080p60 against ffmpeg encoding the same frames, for three presets -------------
if [[ $QUICK != 1 && $SCENES_ONLY != 1 ]]; then
  "$W" render "$scene" --quality final --set points.count=10000 -o "$work/dots.y4m" --quiet
  for preset in ultrafast veryfast medium; do
    echo "== 10k dots, 1920x1080 at 60 fps, preset $preset ($RUNS interleaved rounds)"
    interleaved "$work/dots_$preset.csv" \
      warpreel "$W render $scene --quality final --set points.count=10000 --preset $preset -o $work/w.mp4 --quiet" \
      floor "${off[*]} ffmpeg -y -loglevel error -i $work/dots.y4m -c:v libx264 -crf 23 -preset $preset -pix_fmt yuv420p $work/f.mp4"
    read -r a _ <<< "$(stat_of "$work/dots_$preset.csv" warpreel)"
    read -r b _ <<< "$(stat_of "$work/dots_$preset.csv" floor)"
    r=$(ratio "$a" "$b")
    dots_rows+=("$(printf '%-44s %10s %10s %8s  %-22s %s' "10k dots 1080p60 4 s, $preset / floor" "${a}s" "${b}s" \
      "$r" "≤ 1.10" "$(met "$r" 1.10)")")
    dots_rows+=("$(printf '%-44s %10s %10s %8s' "  median of the rounds' ratios" "" "" \
      "$(round_ratio "$work/dots_$preset.csv" warpreel floor)")")
  done
  rm -f "$work/dots.y4m"
fi

# 3. Every built-in scene at 10k points, 1080p60, its costliest 4 s, against the floor ------------
# (issue 20). The window of each scene is the 240 frames that cost us the most to draw (its 3D
# stages orbiting, its grids moving), found once with `warpreel bench --only frames`' timings
# over every frame; SCENES="ggx triangle" runs only those. Targets: the median of the rounds'
# ratios <= 1.10 at veryfast and medium, <= 1.15 at ultrafast.
declare -A window=([box_muller_gaussian]=780:1020 [cosine_hemisphere]=60:300 [ggx]=60:300
                   [importance_sampling]=60:300 [spherical_cap]=60:300)
scene_rows=()
if [[ $QUICK != 1 ]]; then
  for name in $("$W" list scenes | awk '{ print $1 }'); do
    [[ -n ${SCENES:-} && " $SCENES " != *" $name "* ]] && continue
    frames=${window[$name]:-0:240}
    "$W" render "$name" --quality final --count 10000 --frames "$frames" -o "$work/scene.y4m" --quiet
    for preset in ultrafast veryfast medium; do
      echo "== $name frames $frames, 10k points, 1920x1080 at 60 fps, preset $preset ($RUNS interleaved rounds)"
      interleaved "$work/scene_${name}_$preset.csv" \
        warpreel "$W render $name --quality final --count 10000 --frames $frames --preset $preset -o $work/w.mp4 --quiet" \
        floor "${off[*]} ffmpeg -y -loglevel error -i $work/scene.y4m -c:v libx264 -crf 23 -preset $preset -pix_fmt yuv420p $work/f.mp4"
      read -r a _ <<< "$(stat_of "$work/scene_${name}_$preset.csv" warpreel)"
      read -r b _ <<< "$(stat_of "$work/scene_${name}_$preset.csv" floor)"
      r=$(round_ratio "$work/scene_${name}_$preset.csv" warpreel floor)
      limit=$([[ $preset == ultrafast ]] && echo 1.15 || echo 1.10)
      scene_rows+=("$(printf '%-22s %-10s %-10s %10s %10s %8s  %-8s %s' "$name" "$frames" "$preset" "${a}s" \
        "${b}s" "$r" "≤ $limit" "$(met "$r" "$limit")")")
    done
    rm -f "$work/scene.y4m"
  done
fi

# 4. GIF, still, memory ------------------------------------------------------------------------
if [[ $SCENES_ONLY != 1 ]]; then
  echo "== GIF 480p15 and the 10k-point still"
  hyperfine -N --warmup 1 --runs "$RUNS" --export-csv "$work/misc.csv" \
    -n gif "$W render $scene --quality draft -o $work/ref.gif --quiet" \
    -n still "$W stage cosine_hemisphere --stage 3 --set points.count=10000 -o $work/still.png" \
    -n version "$W --version" | grep -E 'Benchmark|Time'
  read -r gif _ <<< "$(stat_of "$work/misc.csv" gif)"
  read -r still _ <<< "$(stat_of "$work/misc.csv" still)"
  read -r startup _ <<< "$(stat_of "$work/misc.csv" version)"
  gif_mem=$(peak_of "$W" render "$scene" --quality draft -o "$work/ref.gif" --quiet)
  if [[ $QUICK != 1 ]]; then
    echo "== peak memory at 1080p60: 4 s and 40 s"
    long=(--set stage.1.hold=5 --set stage.2.transition=12.5 --set stage.2.hold=5 --set stage.3.transition=12.5
          --set stage.3.hold=5)
    mem4=${mem_ours[final]}
    mem40=$(peak_of "$W" render "$scene" --quality final "${long[@]}" -o "$work/long.mp4" --quiet)
    mem4u=$(peak_of "$W" render "$scene" --quality final --preset ultrafast -o "$work/w.mp4" --quiet)
    mem40u=$(peak_of "$W" render "$scene" --quality final --preset ultrafast "${long[@]}" -o "$work/long.mp4" --quiet)
  fi
fi

# The tables -------------------------------------------------------------------------------------
echo
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
if [[ $SCENES_ONLY != 1 ]]; then
  printf '%-30s %16s %16s %16s %16s %12s\n' "reference scene (mean ± sd s)" "warpreel" "ffmpeg floor" \
    "ffmpeg, THP on" "matplotlib" "Manim CE*"
  for entry in "${sizes[@]}"; do
    read -r quality size fps <<< "$entry"
    manim=$([[ $quality == draft ]] && echo 17.3 || echo 64.6)
    read -r o os <<< "${ours[$quality]}"
    read -r f fs <<< "${floor[$quality]}"
    i="—" && [[ -n ${installed[$quality]:-} ]] && read -r im is <<< "${installed[$quality]}" && i="$im ± $is"
    p="—" && [[ -n ${peer[$quality]:-} ]] && read -r pm ps <<< "${peer[$quality]}" && p="$pm ± $ps"
    printf '%-30s %16s %16s %16s %16s %12s\n' "$size ${fps} fps" "$o ± $os" "$f ± $fs" "$i" "$p" "$manim"
    printf '%-30s %16s %16s %16s %16s %12s\n' "  peak memory MB" "${mem_ours[$quality]}" "${mem_floor[$quality]}" \
      "—" "${mem_peer[$quality]:-—}" "$([[ $quality == final ]] && echo 664 || echo —)"
    printf '%-30s %16s %16s %16s %16s %12s\n' "  time / warpreel's time" "1.00" "$(ratio "$f" "$o")" \
      "$([[ -n ${im:-} ]] && ratio "$im" "$o" || echo —)" "$([[ -n ${pm:-} ]] && ratio "$pm" "$o" || echo —)" \
      "$(ratio "$manim" "$o")"
    unset pm im
  done
  echo "* Manim CE: not installable here (not in Debian, no PyPI access); the issue's numbers, reported, not measured here."
  echo "  'floor' is ffmpeg encoding warpreel's own y4m of the scene with the same settings, with transparent"
  echo "  huge pages off as warpreel runs; 'ffmpeg, THP on' the same as installed. Above 1 in the"
  echo "  last row: warpreel is that many times faster; below 1: slower."
  echo
  printf '%-44s %10s %10s %8s  %-22s %s\n' "target" "warpreel" "reference" "ratio" "target" "met"
  read -r o480 _ <<< "${ours[draft]}"
  row "reference 480p15, whole process" "${o480}s" "—" "—" "≤ 1.0 s" "$(met "$o480" 1.0)"
  if [[ $QUICK != 1 ]]; then
    read -r o1080 _ <<< "${ours[final]}"
    read -r f1080 _ <<< "${floor[final]}"
    r=$(ratio "$o1080" "$f1080")
    row "reference 1080p60 / ffmpeg floor" "${o1080}s" "${f1080}s" "$r" "≤ 1.10" "$(met "$r" 1.10)"
    row "  median of the rounds' ratios" "" "" "$(round_ratio "$work/ref_final.csv" warpreel floor)" "" ""
    row "peak memory 1080p60, medium: 4 s | 40 s" "${mem4}MB" "${mem40}MB" "$(ratio "$mem40" "$mem4")" \
      "≤ 150 MB, ±10%" "$(met "$mem40" 150)"
    row "  x264 alone at medium (the floor's peak)" "${mem_floor[final]}MB" "—" "—" "" ""
    row "peak memory 1080p60, ultrafast: 4 s | 40 s" "${mem4u}MB" "${mem40u}MB" "$(ratio "$mem40u" "$mem4u")" \
      "≤ 150 MB, ±10%" "$(met "$mem40u" 150)"
  fi
  row "GIF 480p15 4 s, whole process" "${gif}s" "—" "—" "≤ 3 s" "$(met "$gif" 3)"
  row "  its peak memory" "${gif_mem}MB" "—" "—" "bounded" ""
  row "stage still 10k points 1080p, whole process" "${still}s" "—" "—" "≤ 0.100 s" "$(met "$still" 0.1)"
  row "  of which process start (warpreel --version)" "${startup}s" "—" "—" "" ""
  printf '%s\n' "${rows[@]}"
  [[ ${#dots_rows[@]} -gt 0 ]] && printf '%s\n' "${dots_rows[@]}"
  echo "(10k dots blitted into a 1080p frame and the SVG frame of 10k dots: warpreel bench, section 5.)"
fi
if [[ ${#scene_rows[@]} -gt 0 ]]; then
  echo
  printf '%-22s %-10s %-10s %10s %10s %8s  %-8s %s\n' "every scene, 10k points" "frames" "preset" "warpreel" \
    "floor" "ratio" "target" "met"
  printf '%s\n' "${scene_rows[@]}"
  echo "(mean wall times of the rounds; ratio: the median of the rounds' own ratios, warpreel / floor)"
fi

# 5. What x264's lookahead and preset cost in memory, time, size and quality at 1080p (the README's
# --lookahead table): one run each, PSNR of the MP4 against our lossless y4m of the same frames
if [[ $QUICK != 1 && $SCENES_ONLY != 1 ]]; then
  echo
  "$W" render "$scene" --quality final -o "$work/ref.y4m" --quiet
  printf '%-36s %8s %8s %8s %9s\n' "1080p60 4 s, crf 23" "wall s" "peak MB" "kB" "PSNR dB"
  for args in "" "--lookahead 20" "--lookahead 10" "--lookahead 0" "--preset veryfast" "--preset ultrafast"; do
    /usr/bin/time -f '%e %M' -o "$work/mem" "$W" render "$scene" --quality final $args -o "$work/la.mp4" --quiet > /dev/null 2>&1
    read -r wall kb < "$work/mem"
    psnr=$(ffmpeg -i "$work/la.mp4" -i "$work/ref.y4m" -lavfi psnr -f null - 2>&1 | grep -o 'average:[0-9.inf]*' | cut -d: -f2)
    printf '%-36s %8s %8d %8d %9s\n' "${args:-medium (default)}" "$wall" $((kb / 1024)) $(($(stat -c %s "$work/la.mp4") / 1000)) "$psnr"
  done
  rm -f "$work/ref.y4m"
fi
