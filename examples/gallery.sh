#!/bin/sh
# The gallery (docs/gallery): one picture per topic of the course, each rendered by the
# `nyquist` command from a scene file in examples/scenes or by an example. Run from the
# repository's root: `sh examples/gallery.sh`. The pictures of scenes that read ../shared/data
# (the Ryfjallet cube map, the Cornell box) are skipped with a note when it is absent.
set -eu
out=docs/gallery
mkdir -p "$out"
cargo build --release --features cli --quiet
cargo build --release --features cli --quiet --examples
n=target/release/nyquist
s=examples/scenes

# Projection: perspective, then orthographic.
$n render $s/projection.toml -o $out/perspective.png
$n render $s/projection.toml -o $out/orthographic.png --ortho 9
# Antialiasing: one sample, then 8x MSAA.
$n render $s/projection.toml -o $out/aliased.png --samples 1
$n render $s/projection.toml -o $out/msaa8.png --samples 8
# Shading frequency with textures: flat, Gouraud, Phong.
for f in flat gouraud phong; do
    $n render $s/shading.toml -o $out/$f.png --frequency $f
done
# Texture filters on a grazing checker.
for f in nearest bilinear trilinear aniso ewa; do
    $n render $s/filters.toml -o $out/filter-$f.png --filter $f
done
# Transparency: sorted and exact.
for t in sorted exact; do
    $n render $s/glass.toml -o $out/glass-$t.png --transparency $t
done
# Visibility and transparency failures, side by side, and bump against displacement.
target/release/examples/painter --out $out
target/release/examples/transparency --out $out
# Environment mapping: a mirror and a glass sphere in the Ryfjallet cube map, and the Cornell
# box whose spheres reflect cube-map probes of the box (both read ../shared/data).
if [ -d ../shared/data ]; then
    $n render $s/mirror_sphere.toml -o $out/mirror_sphere.png
    $n render $s/cornell_sphere.toml -o $out/cornell_sphere.png
else
    echo "gallery: ../shared/data is absent: mirror_sphere.png and cornell_sphere.png kept as they are"
fi
