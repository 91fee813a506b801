# The prefilter's knobs against the error of --shading pbr (bench/pbr_sweep.sh passes dir and
# out). pbr-knobs-{samples,face,levels}.dat (gp_pbr_sweep): value, prefilter ms median, min,
# max, mean error over the ten spheres, the worst sphere's mean (8-bit levels).
set terminal pngcairo size 1100,700 font "DejaVu Sans,11"
set output sprintf("%s/error-vs-time-pbr.png", out)
set logscale x
set xrange [10:3000]
set key outside right top
set grid xtics ytics mxtics lc rgb "#dddddd"
set key outside right top
set title "--shading pbr against its ground truth, samples/pbr (10 spheres, 160 px)\nprefilter time (CPU, once per environment; median, bars min-max) against error\none knob at a time from face 128 px, 6 levels, 64 samples; labels: the knob's value"
set xlabel "prefilter time, ms (log)"
set ylabel "mean |GL - truth|, 8-bit levels"
f(k) = sprintf("%s/pbr-knobs-%s.dat", dir, k)
plot f("samples") using 2:5:3:4 with xerrorlines pt 7 ps 1.2 lc rgb "#1f77b4" title "samples per texel (4-256)", \
     f("samples") using 2:5:1 with labels font ",8" offset char 0.4,char 0.8 left notitle, \
     f("face") using 2:5:3:4 with xerrorlines pt 5 ps 1.2 lc rgb "#2ca02c" title "face size (16-128 px)", \
     f("face") using 2:5:1 with labels font ",8" offset char 0.4,char -0.8 left notitle, \
     f("levels") using 2:5:3:4 with xerrorlines pt 9 ps 1.4 lc rgb "#d62728" title "mip levels (2-8)", \
     f("levels") using 2:5:1 with labels font ",8" offset char -1.2,char 0.8 left notitle, \
     f("samples") using 2:6 with points pt 6 ps 1.0 lc rgb "#1f77b4" title "  worst sphere's mean, samples", \
     f("face") using 2:6 with points pt 4 ps 1.0 lc rgb "#2ca02c" title "  worst sphere's mean, face", \
     f("levels") using 2:6 with points pt 8 ps 1.0 lc rgb "#d62728" title "  worst sphere's mean, levels"
