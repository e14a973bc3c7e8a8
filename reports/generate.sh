#!/usr/bin/env bash
# Regenerates every report in reports/ with the project's own commands (deterministic output).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/artisan-design
$bin analyze robots/artisan4/artisan4.urdf --tip wrist --samples 65536 \
  --json reports/artisan4-analysis.json > reports/artisan4-analysis.txt
# The PUMA 560's wrist point, its wrist links carried by link 3 (SPEC §7).
$bin analyze robots/puma560/puma560.urdf --tip link3 --point -0.0203,-0.4331,0 --samples 65536 \
  --json reports/puma560-analysis.json > reports/puma560-analysis.txt
# The same analyses as figures and a report that opens in any browser (report.html, report.md
# and SVG figures, one directory per robot; the statistics are those of the JSON above).
$bin analyze robots/artisan4/artisan4.urdf --tip wrist --samples 65536 \
  --report reports/artisan4-analysis > /dev/null
$bin analyze robots/puma560/puma560.urdf --tip link3 --point -0.0203,-0.4331,0 --samples 65536 \
  --report reports/puma560-analysis > /dev/null
# The design study of the ARTISAN-like arm (SPEC §6, §7): optimized URDF, actuators,
# result.json, summary.txt and report.html in reports/artisan4/.
$bin optimize robots/artisan4/design.toml --quiet > /dev/null
# The trade-off front: one study per point of a sweep of the cost weights (each point an
# independent job), gathered by merge into reports/artisan4/front.{txt,json,svg}.
for k in 0 1 2 3 4; do
  $bin optimize robots/artisan4/design.toml --sweep-index "$k" --quiet > /dev/null || [ $? -eq 1 ]
done
$bin merge reports/artisan4 > /dev/null
# The same study with the task-space form of the cost, and the designs the two forms give side
# by side with the PUMA 560 (exit 1: a step ended on its iteration limit; the report is written).
$bin optimize robots/artisan4/design.toml --cost-form task --quiet > /dev/null || [ $? -eq 1 ]
$bin compare \
  "robots/puma560/puma560.urdf:tip=link3:point=-0.0203,-0.4331,0:payload=2.5:name=PUMA 560" \
  reports/artisan4:name=joint-form reports/artisan4-task:name=task-form \
  --min-radius 0.25 > reports/artisan4-forms.txt
echo "reports written to reports/"
