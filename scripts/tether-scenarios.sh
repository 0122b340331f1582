#!/usr/bin/env bash
# Tether FMU scenarios (issue 5): packages the FMUs, runs examples/tether-mean-wind.ssd and
# examples/tether-gust.ssd through the aerostat master, exports the node shapes and writes the
# CSVs and PNGs into results/:
#   tether-mean-wind.csv, tether-mean-wind-inclination.png  static vs dynamic at rest, 1 h
#   tether-shape.csv, tether-shape.png                      Fig 2.6: static shape, mean wind
#   tether-shape-gust-peak.csv, tether-shape-gust-peak.png  dynamic shape at the gust's peak inclination
#   tether-gust.csv, tether-gust-inclination.png            Fig 4.8: inclination vs time, 10.5 m/s gust
#   tether-gust-tension.png                                 tension at the aerostat and the anchor
# Usage: scripts/tether-scenarios.sh        (honours CARGO_TARGET_DIR)
source "$(dirname "$0")/lib.sh"
aerostat_build
cargo build --release --quiet -p tether-fmu --example shape

"$A" run examples/tether-mean-wind.ssd --fmu-dir "$T/fmu" --stop 3600 --step 0.1 --output-interval 1 \
  --output results/tether-mean-wind.csv
start=$(date +%s.%N)
"$A" run examples/tether-gust.ssd --fmu-dir "$T/fmu" --stop 3600 --step 0.1 --output-interval 1 \
  --output results/tether-gust.csv
end=$(date +%s.%N)
echo "one-hour gust scenario: $(echo "$end - $start" | bc) s wall (aerostat run, incl. loading and CSV)"

"$T/release/examples/shape" --sensitivity --output results/tether-shape.csv
peak_t=$(awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="Tether.inclination_deg") c=i; next} $c>m{m=$c; t=$1} END{print t}' results/tether-gust.csv)
"$T/release/examples/shape" --dynamic-until "$peak_t" --gust-amplitude 10.5 --output results/tether-shape-gust-peak.csv

"$A" plot results/tether-shape.csv --x along_track_m --y altitude_m --label "static, mean wind" \
  --title "Tether shape, baseline in the mean wind (cf. Fig 2.6)" --xlabel "along-track (m)" --ylabel "altitude (m)" \
  --output results/tether-shape.png
"$A" plot results/tether-shape-gust-peak.csv --x along_track_m --y altitude_m --label "dynamic, t = $peak_t s" \
  --title "Tether shape at the peak inclination of the 10.5 m/s gust" --xlabel "along-track (m)" --ylabel "altitude (m)" \
  --output results/tether-shape-gust-peak.png
"$A" plot results/tether-mean-wind.csv --y TetherStatic.inclination_deg --y TetherDynamic.inclination_deg \
  --label static --label "dynamic at rest" --title "Top-segment inclination in the mean wind" \
  --xlabel "time (s)" --ylabel "inclination (deg)" --output results/tether-mean-wind-inclination.png
"$A" plot results/tether-gust.csv --y Tether.inclination_deg --label "inclination of the uppermost element" \
  --title "Response to a 10.5 m/s along-track gust (cf. Fig 4.8)" --xlabel "time (s)" --ylabel "inclination (deg)" \
  --output results/tether-gust-inclination.png
"$A" plot results/tether-gust.csv --y Tether.tension_top --y Tether.tension_ground --y-scale 1e-3 \
  --label "at the aerostat" --label "at the anchor" --title "Tether tension, 10.5 m/s gust" \
  --xlabel "time (s)" --ylabel "tension (kN)" --output results/tether-gust-tension.png
ls -1 results/tether-*
