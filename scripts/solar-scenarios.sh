#!/usr/bin/env bash
# SolarArray scenarios of thesis 3.4 (issue 4): Table 3.1, Fig 3.7 and Figs 3.8-3.9.
#
#   scripts/solar-scenarios.sh            # writes results/solar-*.csv, .md and .png, prints Table 3.1
#
# Packages the FMUs (cargo xtask package), builds the `aerostat` master, runs the coupled
# Atmosphere -> SolarArray system examples/solar-midsummer.ssd through the master library for the
# cap and Redi's stepped array at constant pointing errors 0, 1, 5, 10, 20 deg (example
# `scenarios` of the solar-array-fmu crate), then draws the PNGs with `aerostat plot`.
# Honours CARGO_TARGET_DIR (FMUs in $CARGO_TARGET_DIR/fmu). Extra arguments go to the example
# (e.g. `--step 30`, `--sign -1` for the error below the Sun).
source "$(dirname "$0")/lib.sh"
aerostat_build
cargo run --release --quiet -p solar-array-fmu --example scenarios -- --fmu-dir "$T/fmu" --out-dir results "$@"
if "$A" plot --help >/dev/null 2>&1; then
  "$A" plot results/solar-pointing-curve.csv --x beta_deg \
    --y cap_pct --y aglietti_pct --y redi_pct --y cosine_pct \
    --label "Spherical cap" --label "Stepped (Aglietti 2008)" --label "Stepped (Redi 2011)" --label "Cosine law" \
    --title "Direct power against pointing error (cf. thesis Fig 3.7)" \
    --xlabel "Pointing error (deg)" --ylabel "Power (% of zero error)" --output results/solar-pointing-curve.png
  "$A" plot results/solar-midsummer-power.csv --x time_h --y cap_total_kw --y redi_total_kw \
    --label "Spherical cap" --label "Stepped (Redi)" \
    --title "Total power, 21 June 2026, 6 km, perfect tracking (cf. Fig 3.8)" \
    --xlabel "Time (h UTC)" --ylabel "Power (kW)" --output results/solar-midsummer-total.png
  "$A" plot results/solar-midsummer-power.csv --x time_h --y cap_diffuse_kw --y redi_diffuse_kw \
    --y cap_sky_diffuse_kw --y redi_sky_diffuse_kw \
    --label "Spherical cap, diffuse + reflected" --label "Stepped, diffuse + reflected" \
    --label "Spherical cap, sky diffuse only" --label "Stepped, sky diffuse only" \
    --title "Diffuse and reflected power, 21 June 2026 (cf. Fig 3.9)" \
    --xlabel "Time (h UTC)" --ylabel "Power (kW)" --output results/solar-midsummer-diffuse.png
  echo "wrote results/solar-pointing-curve.png results/solar-midsummer-total.png results/solar-midsummer-diffuse.png"
else
  echo "note: '$A plot' not available; CSVs written, PNGs skipped" >&2
fi
