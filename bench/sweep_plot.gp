# Plots of the error-against-time sweep (bench/run_sweep.sh passes dir and out).
# Data blocks of plot_p{3,4}.dat (gp_sweep): 0 tess tetra fragment, 1 tess tetra vertex,
# 2 tess uv fragment, 3 tess uv vertex, 4 aa finest tetra, 5 aa uv64x32, 6 size 256,
# 7 size 1024, 8 Pareto front of the 512 px rows, 9-11 end-to-end 256/512/1024; columns: ms, RMSE x255,
# label, triangles.
set terminal pngcairo size 1100,760 font "DejaVu Sans,11"
set logscale xy
set grid xtics ytics mxtics mytics lc rgb "#dddddd"
set key outside right top
set ylabel "RMSE against the CPU reference (8-bit levels, all pixels)"

do for [part in "4 3"] {
  set output sprintf("%s/error-vs-time%s.png", out, part eq "4" ? "" : "-part3")
  set title sprintf("Worksheet scene, Part %s: GL render time (draw + glFinish, median) against error\nllvmpipe, 2 cores; reference: analytic ray-sphere, 4 x 4 rays per pixel", part)
  set xlabel "render time per frame, ms (log)"
  f = sprintf("%s/plot_p%s.dat", dir, part)
  plot f index 0 using 1:2 with points pt 7 ps 1.1 lc rgb "#1f77b4" title "tessellation: tetrahedron L0-8, 512 px", \
       f index 1 using 1:2 with points pt 6 ps 1.1 lc rgb "#1f77b4" title "  same, per-vertex normals", \
       f index 2 using 1:2 with points pt 5 ps 1.0 lc rgb "#2ca02c" title "tessellation: UV 8x4-512x256, 512 px", \
       f index 3 using 1:2 with points pt 4 ps 1.0 lc rgb "#2ca02c" title "  same, per-vertex normals", \
       f index 4 using 1:2 with points pt 9 ps 1.4 lc rgb "#d62728" title "AA (msaa 0/4 x ssaa 1/2/4), tetra L8, 512 px", \
       f index 5 using 1:2 with points pt 8 ps 1.4 lc rgb "#ff7f0e" title "AA, sample UV 64x32, 512 px", \
       f index 6 using 1:2 with points pt 13 ps 1.3 lc rgb "#9467bd" title "size 256 (msaa 0/4 x ssaa 1/2), tetra L8", \
       f index 7 using 1:2 with points pt 12 ps 1.3 lc rgb "#8c564b" title "size 1024 (msaa 0/4 x ssaa 1/2), tetra L8", \
       f index 8 using 1:2 with linespoints lw 2 pt 65 ps 2.2 lc rgb "black" title "Pareto front (512 px)", \
       f index 8 using 1:2:3 with labels font ",8" offset char 0.5,char 0.9 left notitle
}

set output sprintf("%s/error-vs-time-e2e.png", out)
set title "End to end (gltf-preview render as a process: start to PNG written), the sample mesh\nlabels: msaa / ssaa"
set xlabel "process wall time, ms (log)"
p3 = sprintf("%s/plot_p3.dat", dir)
p4 = sprintf("%s/plot_p4.dat", dir)
plot p4 index 9 using 1:2 with linespoints pt 7 lc rgb "#9467bd" title "Part 4, 256 px", \
     p4 index 10 using 1:2 with linespoints pt 7 lc rgb "#d62728" title "Part 4, 512 px", \
     p4 index 11 using 1:2 with linespoints pt 7 lc rgb "#8c564b" title "Part 4, 1024 px", \
     p3 index 9 using 1:2 with linespoints pt 6 dt 2 lc rgb "#9467bd" title "Part 3, 256 px", \
     p3 index 10 using 1:2 with linespoints pt 6 dt 2 lc rgb "#d62728" title "Part 3, 512 px", \
     p3 index 11 using 1:2 with linespoints pt 6 dt 2 lc rgb "#8c564b" title "Part 3, 1024 px", \
     p4 index 10 using 1:2:(substr(stringcolumn(3), strstrt(stringcolumn(3), "/") + 1, 99)) with labels font ",8" offset char 0.5,char 0.8 left notitle

set output sprintf("%s/error-vs-time-tessellation.png", out)
set title "Error against tessellation (512 px, no AA)"
set xlabel "triangles (log)"
plot p4 index 0 using 4:2 with linespoints pt 7 lc rgb "#1f77b4" title "Part 4, tetrahedron", \
     p4 index 2 using 4:2 with linespoints pt 5 lc rgb "#2ca02c" title "Part 4, UV sphere", \
     p3 index 0 using 4:2 with linespoints pt 6 dt 2 lc rgb "#1f77b4" title "Part 3, tetrahedron", \
     p3 index 2 using 4:2 with linespoints pt 4 dt 2 lc rgb "#2ca02c" title "Part 3, UV sphere", \
     p3 index 1 using 4:2 with points pt 1 ps 1.5 lc rgb "#1f77b4" title "Part 3, tetrahedron, per-vertex normals", \
     p3 index 3 using 4:2 with points pt 2 ps 1.5 lc rgb "#2ca02c" title "Part 3, UV, per-vertex normals"
