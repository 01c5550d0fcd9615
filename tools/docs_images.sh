#!/bin/bash
# Makes every image that README.md and docs/ show, from the shipped scenes
# and the experiment tools, so that the pictures cannot drift from the code.
#
#     tools/docs_images.sh [--build DIR] [--only readme|shading|spectral|area]...
#     tools/docs_images.sh --list
#
# --list prints the images it makes (paths from the repository's root), one
# a line; tests/docs_images_test.cpp checks that list against the image
# links of README.md and docs/. A run checks that it wrote every listed
# image. The experiments rewrite their tables too (results.csv, summary.md,
# tessellation.md, tcs_delta_e.md); their measured times vary from run to
# run. The area experiments take a few minutes each; --only picks groups.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build

readme_scenes=(cornell_point phong_terms point_vs_directional shininess_grid spot_cone)
shading_images=(tessellation_sheet tessellation_error_vs_time missed_highlight missed_highlight_sweep
                mach_bands mach_squares mach_sphere_gouraud mach_sphere_phong)
spectral_images=(tcs_chart cornell_rgb_vs_spectral cornell_blackbody_wb_A_vs_none
                 tcs_chart_f11_rgb_spectral_balanced)
area_scenes=(occluder grazing cornell_area far_light near_shadow)

images() {
    local group=$1 s
    case $group in
    readme) for s in "${readme_scenes[@]}"; do echo "docs/images/$s.png"; done ;;
    shading) for s in "${shading_images[@]}"; do echo "docs/shading/$s.png"; done ;;
    spectral) for s in "${spectral_images[@]}"; do echo "docs/spectral/$s.png"; done ;;
    area)
        for s in "${area_scenes[@]}"; do
            echo "docs/area/$s/reference.png"
            echo "docs/area/$s/error_vs_time.png"
            echo "docs/area/$s/error_16.png"
        done
        echo "docs/area/far_light/compare.png"
        ;;
    esac
}

groups=()
list=0
while [ $# -gt 0 ]; do
    case $1 in
    --list) list=1 ;;
    --build) build=$(cd "$2" && pwd); shift ;;
    --only) groups+=("$2"); shift ;;
    *) echo "usage: $0 [--build DIR] [--only readme|shading|spectral|area]... | --list" >&2; exit 2 ;;
    esac
    shift
done
[ ${#groups[@]} -gt 0 ] || groups=(readme shading spectral area)

if [ $list = 1 ]; then
    for g in readme shading spectral area; do images $g; done
    exit 0
fi

cd "$root"
glanz=$build/glanz
start=$(mktemp)
trap 'rm -f "$start"' EXIT
ninja -C "$build" glanz tcs_chart >/dev/null

for g in "${groups[@]}"; do
    echo "== $g" >&2
    case $g in
    readme)
        for s in "${readme_scenes[@]}"; do "$glanz" render "scenes/$s.json" -o "docs/images/$s.png" --quiet; done ;;
    shading)
        /usr/bin/python3 tools/shading/experiments.py --glanz "$glanz" --out docs/shading ;;
    spectral)
        "$build/tcs_chart" docs/spectral
        # The shipped spectral scenes side by side (left to right, top to
        # bottom), as docs/experiments/spectral.md describes them.
        tmp=$(mktemp -d)
        half=(--set image.width=256 --set image.height=256)
        "$glanz" render scenes/spectral/cornell_blackbody.json -o "$tmp/wb.png" --quiet "${half[@]}"
        "$glanz" render scenes/spectral/cornell_blackbody.json -o "$tmp/none.png" --quiet "${half[@]}" \
            --set color.white_balance=none
        oiiotool "$tmp/wb.png" "$tmp/none.png" --mosaic 2x1 -o docs/spectral/cornell_blackbody_wb_A_vs_none.png
        "$glanz" render scenes/spectral/tcs_chart_f11.json -o "$tmp/rgb.png" --quiet --set color=rgb
        "$glanz" render scenes/spectral/tcs_chart_f11.json -o "$tmp/spectral.png" --quiet --set color.white_balance=none
        "$glanz" render scenes/spectral/tcs_chart_f11.json -o "$tmp/balanced.png" --quiet --set color.white_balance=F11
        oiiotool "$tmp/rgb.png" "$tmp/spectral.png" "$tmp/balanced.png" --mosaic 1x3 \
            -o docs/spectral/tcs_chart_f11_rgb_spectral_balanced.png
        rm -r "$tmp"
        ;;
    area)
        x=tools/area/experiment.py
        /usr/bin/python3 $x --glanz "$glanz" --scene scenes/area/occluder.json --light 1 \
            --strategies uniform,stratified,solid-angle,sobol,analytic --samples 1,4,16,64,256 --out docs/area/occluder
        /usr/bin/python3 $x --glanz "$glanz" --scene scenes/area/grazing.json --light 1 --out docs/area/grazing
        /usr/bin/python3 $x --glanz "$glanz" --scene scenes/area/cornell_area.json --light 1 --out docs/area/cornell_area
        /usr/bin/python3 $x --glanz "$glanz" --scene scenes/area/far_light.json --light 1 \
            --compare scenes/area/far_light_point.json --out docs/area/far_light
        /usr/bin/python3 $x --glanz "$glanz" --scene scenes/area/near_shadow.json --light 1 --out docs/area/near_shadow
        ;;
    *) echo "$0: unknown group $g" >&2; exit 2 ;;
    esac
done

# Every image of the groups run must have been written now.
missing=0
for g in "${groups[@]}"; do
    while read -r f; do
        if [ ! "$f" -nt "$start" ]; then echo "$0: $f was not written" >&2; missing=1; fi
    done < <(images "$g")
done
exit $missing
