#!/usr/bin/env bash
# Runs lcrender as a new user would, with broken input: each case must exit 1 with "file:line:col: error:",
# never crash, and leave an existing output file byte for byte as it was.
set -u
lcrender="$(realpath "$1")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
passed=0

header='Film "rgb" "integer xresolution" [16] "integer yresolution" [16] "string filename" "out.png"
Sampler "independent" "integer pixelsamples" [2]
Camera "perspective"
WorldBegin
LightSource "point" "rgb I" [1 1 1]
'
printf 'precious bytes' > out.png

# expect_error NAME EXPECTED_LOCATION_REGEX lcrender-args...
expect_error() {
  local name="$1" pattern="$2"
  shift 2
  "$lcrender" --quiet --outfile out.png "$@" > stdout.txt 2> stderr.txt
  local rc=$?
  local ok=1
  if [ $rc -ne 1 ]; then echo "FAIL $name: exit status $rc, expected 1"; ok=0; fi
  if ! grep -Eq "$pattern" stderr.txt; then echo "FAIL $name: stderr lacks /$pattern/:"; cat stderr.txt; ok=0; fi
  if [ "$(cat out.png)" != "precious bytes" ]; then echo "FAIL $name: out.png was clobbered"; ok=0; fi
  if ls out.png.tmp* out.tmp* >/dev/null 2>&1; then echo "FAIL $name: temporary files left behind"; ok=0; fi
  if [ $ok -eq 1 ]; then passed=$((passed + 1)); echo "ok   $name"; else failures=$((failures + 1)); fi
}

expect_error "missing scene file" "nope\.pbrt.*error:.*(cannot|open|exist)" nope.pbrt

printf '%sMaterial "diffuse" "rgb reflectanse" [0.5 0.5 0.5]\nShape "sphere"\n' "$header" > misspelled.pbrt
expect_error "misspelled parameter" "misspelled\.pbrt:6:[0-9]+: error:.*reflectanse" misspelled.pbrt

printf '%sShape "sphere" "float radius" "big"\n' "$header" > wrongtype.pbrt
expect_error "wrong parameter type" "wrongtype\.pbrt:6:[0-9]+: error:" wrongtype.pbrt

printf '%sLightSource "point" "rgb I" [1 -2 1]\n' "$header" > negative.pbrt
expect_error "negative rgb" "negative\.pbrt:6:[0-9]+: error:" negative.pbrt

printf '%sShape "trianglemesh" "point3 P" [0 0 0 1 0 0 nan 1 0] "integer indices" [0 1 2]\n' "$header" > nan.pbrt
expect_error "NaN in P" "nan\.pbrt:6:[0-9]+: error:" nan.pbrt

# A binary PLY whose vertex data stops short of what its header promises.
{
  printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n'
  printf 'property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n'
  printf '\x00\x00\x00\x00\x00\x00\x00\x00'
} > truncated.ply
printf '%sShape "plymesh" "string filename" "truncated.ply"\n' "$header" > ply.pbrt
expect_error "truncated PLY" "ply\.pbrt:6:[0-9]+: error:.*truncated\.ply.*truncated" ply.pbrt

# More malformed PLY files (host/shapes/ply_reader.h): each an error at the Shape line naming the file.
ply_case() {  # ply_case NAME EXPECTED_REGEX PRINTF_FORMAT_OF_THE_PLY_BYTES
  printf "$3" > "$1.ply"
  printf '%sAttributeBegin\nShape "plymesh" "string filename" "%s.ply"\nAttributeEnd\n' "$header" "$1" > "$1.pbrt"
  expect_error "PLY: $1" "$1\.pbrt:7:[0-9]+: error: plymesh \"[^\"]*$1\.ply\": .*$2" "$1.pbrt"
}
ascii_head='ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n'
ascii_face="${ascii_head}element face 1\nproperty list uchar int vertex_indices\nend_header\n"
ply_case pentagon "face 0 has 5 vertices" "${ascii_face}0 0 0\n1 0 0\n0 1 0\n5 0 1 2 0 1\n"
ply_case badindex "vertex index 3 of face 0 out of range" "${ascii_face}0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"
ply_case nanply '"z" is nan' "${ascii_face}0 0 nan\n1 0 0\n0 1 0\n3 0 1 2\n"
ply_case floatcount "integer type" "${ascii_head}element face 1\nproperty list float int vertex_indices\nend_header\n"
binary_head='ply\nformat binary_little_endian 1.0\nelement vertex 2147483647\nproperty float x\nproperty float y\n'
ply_case absurd "counts are wrong" "${binary_head}property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\003"
ply_case offfile "not a PLY file" 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n'

printf 'Integrator "bdpt"\n%s' "$header" > bdpt.pbrt
expect_error "unknown integrator" "bdpt\.pbrt:1:[0-9]+: error:.*bdpt.*path.*volpath.*--integrator" bdpt.pbrt

printf '%sFrobnicate "x"\n' "$header" > directive.pbrt
expect_error "unknown directive" "directive\.pbrt:6:[0-9]+: error:.*Frobnicate" directive.pbrt

printf '%sShape "sphere" "float radius" [1\n' "$header" > unterminated.pbrt
expect_error "unterminated list" "unterminated\.pbrt:[0-9]+:[0-9]+: error:" unterminated.pbrt

# A good scene renders and replaces the output; the stats file has the required keys.
printf '%sShape "sphere"\n' "$header" > good.pbrt
if "$lcrender" --quiet --outfile out.png --stats stats.json good.pbrt && [ "$(cat out.png)" != "precious bytes" ] &&
   grep -q '"render_seconds"' stats.json && grep -q '"total_seconds"' stats.json && grep -q '"spp"' stats.json &&
   grep -q '"resolution"' stats.json && grep -q '"integrator"' stats.json; then
  passed=$((passed + 1)); echo "ok   good scene renders and writes stats"
else
  failures=$((failures + 1)); echo "FAIL good scene"; cat stats.json 2>/dev/null
fi

# An output name without an extension ("dir/.exr" names a hidden file ".exr") is refused before rendering,
# by the writer's own test (it used to render first and fail in the writer).
mkdir -p outdir
"$lcrender" --quiet --outfile outdir/.exr good.pbrt > stdout.txt 2> stderr.txt
rc=$?
if [ $rc -eq 1 ] && grep -q 'output file "outdir/.exr" has an unsupported extension' stderr.txt &&
   [ ! -e outdir/.exr ]; then
  passed=$((passed + 1)); echo "ok   output name without an extension refused before rendering"
else
  failures=$((failures + 1)); echo "FAIL output name without an extension (exit $rc):"; cat stderr.txt
fi

# Resources: a VPL count that cannot fit in memory is refused before anything is built.
printf 'precious bytes' > out.png
expect_error "VPL count beyond memory" "error:.*vpls.*MiB" --integrator 'lightcuts "integer vpls" [2000000000]' good.pbrt

# Media: the many-light integrators do not simulate them yet, and say so at the line where the medium enters.
printf 'MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [0.1 0.1 0.1] "rgb sigma_s" [0.5 0.5 0.5]\n%sAttributeBegin\nMediumInterface "fog" ""\nShape "sphere"\nAttributeEnd\n' "$header" > media.pbrt
for integrator in vpl lightcuts mdlc mrcs; do
  "$lcrender" --spp 1 --resolution 8x8 --outfile media.exr --integrator "$integrator \"integer vpls\" [50]" media.pbrt 2> media.txt
  rc=$?
  if [ $rc -eq 0 ] && grep -Eq "media\.pbrt:9:[0-9]+: warning:.*$integrator.*participating media.*volpath" media.txt; then
    passed=$((passed + 1)); echo "ok   $integrator warns that it renders the medium as vacuum"
  else
    failures=$((failures + 1)); echo "FAIL $integrator on a medium (exit $rc):"; cat media.txt
  fi
done
"$lcrender" --spp 1 --resolution 8x8 --outfile media.exr --integrator volpath media.pbrt 2> media.txt
if grep -q "participating media" media.txt; then
  failures=$((failures + 1)); echo "FAIL volpath warns about media:"; cat media.txt
else
  passed=$((passed + 1)); echo "ok   volpath renders the medium without that warning"
fi

# SIGINT: the render stops, writes out.partial.exr, leaves out.exr alone.
printf 'precious exr' > out.exr
printf 'Film "rgb" "integer xresolution" [256] "integer yresolution" [256]\nSampler "independent" "integer pixelsamples" [100000]\nCamera "perspective"\nWorldBegin\nLightSource "point" "rgb I" [1 1 1]\nShape "sphere"\n' > long.pbrt
"$lcrender" --quiet --nthreads 2 --outfile out.exr long.pbrt 2> sigint.txt &
pid=$!
# A background job of a non-interactive shell starts with SIGINT ignored, so a signal sent before lcrender has
# installed its handler would be lost (slow starts: sanitizer builds). Wait until the handler is there
# (SigCgt bit 2 in /proc), then until the render has run for a moment.
caught=0
for _ in $(seq 1 600); do
  mask=$(awk '/^SigCgt:/ {print $2}' /proc/$pid/status 2>/dev/null || true)
  if [ -n "$mask" ] && (( (16#$mask >> 1) & 1 )); then caught=1; break; fi
  sleep 0.1
done
sleep 1
kill -INT $pid
timeout 60 tail --pid=$pid -f /dev/null || { echo "lcrender did not stop within 60 s of SIGINT"; kill -9 $pid; }
wait $pid
rc=$?
[ $caught -eq 1 ] || echo "note: never saw lcrender's SIGINT handler in /proc/$pid/status"
if [ $rc -eq 130 ] && [ "$(cat out.exr)" = "precious exr" ] && [ -s out.partial.exr ]; then
  passed=$((passed + 1)); echo "ok   SIGINT writes a partial image beside the untouched target"
else
  failures=$((failures + 1)); echo "FAIL SIGINT: rc=$rc"; cat sigint.txt; ls -la
fi

echo "$passed passed, $failures failed"
[ $failures -eq 0 ]
