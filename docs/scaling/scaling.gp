reset
set terminal svg size 720,480 dynamic background rgb 'white'
set output 'scaling_build.svg'
set datafile separator ','
set key top left
set logscale xy
set xlabel 'joints n (lines: standard DH; points alone: modified DH)'
set grid
set xrange [1.8:26]
set xtics (2,3,4,6,8,10,12,16,20,24)
set ylabel 'seconds'
set title 'Generation and -O2 compilation'
plot 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $4 : 1/0) with linespoints lt 1 pt 7 title 'generate', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $4 : 1/0) with points lt 1 pt 7 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $16 : 1/0) with linespoints lt 2 pt 5 title 'compile -O2', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $16 : 1/0) with points lt 2 pt 5 notitle
unset output
reset
set terminal pngcairo size 720,480
set output 'scaling_build.png'
set datafile separator ','
set key top left
set logscale xy
set xlabel 'joints n (lines: standard DH; points alone: modified DH)'
set grid
set xrange [1.8:26]
set xtics (2,3,4,6,8,10,12,16,20,24)
set ylabel 'seconds'
set title 'Generation and -O2 compilation'
plot 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $4 : 1/0) with linespoints lt 1 pt 7 title 'generate', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $4 : 1/0) with points lt 1 pt 7 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $16 : 1/0) with linespoints lt 2 pt 5 title 'compile -O2', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $16 : 1/0) with points lt 2 pt 5 notitle
unset output
reset
set terminal svg size 720,480 dynamic background rgb 'white'
set output 'scaling_memory.svg'
set datafile separator ','
set key top left
set logscale xy
set xlabel 'joints n (lines: standard DH; points alone: modified DH)'
set grid
set xrange [1.8:26]
set xtics (2,3,4,6,8,10,12,16,20,24)
set ylabel 'peak resident memory (MB)'
set title 'Peak memory'
plot 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $6 : 1/0) with linespoints lt 1 pt 7 title 'generator', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $6 : 1/0) with points lt 1 pt 7 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $18 : 1/0) with linespoints lt 2 pt 5 title 'compiler', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $18 : 1/0) with points lt 2 pt 5 notitle
unset output
reset
set terminal pngcairo size 720,480
set output 'scaling_memory.png'
set datafile separator ','
set key top left
set logscale xy
set xlabel 'joints n (lines: standard DH; points alone: modified DH)'
set grid
set xrange [1.8:26]
set xtics (2,3,4,6,8,10,12,16,20,24)
set ylabel 'peak resident memory (MB)'
set title 'Peak memory'
plot 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $6 : 1/0) with linespoints lt 1 pt 7 title 'generator', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $6 : 1/0) with points lt 1 pt 7 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $18 : 1/0) with linespoints lt 2 pt 5 title 'compiler', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $18 : 1/0) with points lt 2 pt 5 notitle
unset output
reset
set terminal svg size 720,480 dynamic background rgb 'white'
set output 'scaling_ops.svg'
set datafile separator ','
set key top left
set logscale xy
set xlabel 'joints n (lines: standard DH; points alone: modified DH)'
set grid
set xrange [1.8:26]
set xtics (2,3,4,6,8,10,12,16,20,24)
set ylabel 'flops (mul + add)'
set title 'Operation count per kernel'
set key top left maxrows 4
plot 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $7 : 1/0) with linespoints lt 1 pt 4 title 'FK', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $7 : 1/0) with points lt 1 pt 4 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $8 : 1/0) with linespoints lt 2 pt 5 title 'J', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $8 : 1/0) with points lt 2 pt 5 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $9 : 1/0) with linespoints lt 3 pt 6 title 'Jdot', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $9 : 1/0) with points lt 3 pt 6 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $10 : 1/0) with linespoints lt 4 pt 7 title 'M', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $10 : 1/0) with points lt 4 pt 7 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $11 : 1/0) with linespoints lt 5 pt 8 title 'C', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $11 : 1/0) with points lt 5 pt 8 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $12 : 1/0) with linespoints lt 6 pt 9 title 'g', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $12 : 1/0) with points lt 6 pt 9 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $13 : 1/0) with linespoints lt 7 pt 10 title 'tau', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $13 : 1/0) with points lt 7 pt 10 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $14 : 1/0) with linespoints lt 8 pt 11 title 'T', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $14 : 1/0) with points lt 8 pt 11 notitle
unset output
reset
set terminal pngcairo size 720,480
set output 'scaling_ops.png'
set datafile separator ','
set key top left
set logscale xy
set xlabel 'joints n (lines: standard DH; points alone: modified DH)'
set grid
set xrange [1.8:26]
set xtics (2,3,4,6,8,10,12,16,20,24)
set ylabel 'flops (mul + add)'
set title 'Operation count per kernel'
set key top left maxrows 4
plot 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $7 : 1/0) with linespoints lt 1 pt 4 title 'FK', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $7 : 1/0) with points lt 1 pt 4 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $8 : 1/0) with linespoints lt 2 pt 5 title 'J', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $8 : 1/0) with points lt 2 pt 5 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $9 : 1/0) with linespoints lt 3 pt 6 title 'Jdot', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $9 : 1/0) with points lt 3 pt 6 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $10 : 1/0) with linespoints lt 4 pt 7 title 'M', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $10 : 1/0) with points lt 4 pt 7 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $11 : 1/0) with linespoints lt 5 pt 8 title 'C', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $11 : 1/0) with points lt 5 pt 8 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $12 : 1/0) with linespoints lt 6 pt 9 title 'g', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $12 : 1/0) with points lt 6 pt 9 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $13 : 1/0) with linespoints lt 7 pt 10 title 'tau', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $13 : 1/0) with points lt 7 pt 10 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $14 : 1/0) with linespoints lt 8 pt 11 title 'T', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $14 : 1/0) with points lt 8 pt 11 notitle
unset output
reset
set terminal svg size 720,480 dynamic background rgb 'white'
set output 'scaling_calls.svg'
set datafile separator ','
set key top left
set logscale xy
set xlabel 'joints n (lines: standard DH; points alone: modified DH)'
set grid
set xrange [1.8:26]
set xtics (2,3,4,6,8,10,12,16,20,24)
set ylabel 'ns per call'
set title 'Time per call (generated)'
set key top left maxrows 4
plot 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $19 : 1/0) with linespoints lt 1 pt 4 title 'FK', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $19 : 1/0) with points lt 1 pt 4 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $20 : 1/0) with linespoints lt 2 pt 5 title 'J', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $20 : 1/0) with points lt 2 pt 5 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $21 : 1/0) with linespoints lt 3 pt 6 title 'Jdot', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $21 : 1/0) with points lt 3 pt 6 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $22 : 1/0) with linespoints lt 4 pt 7 title 'M', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $22 : 1/0) with points lt 4 pt 7 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $23 : 1/0) with linespoints lt 5 pt 8 title 'C', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $23 : 1/0) with points lt 5 pt 8 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $24 : 1/0) with linespoints lt 6 pt 9 title 'g', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $24 : 1/0) with points lt 6 pt 9 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $25 : 1/0) with linespoints lt 7 pt 10 title 'tau', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $25 : 1/0) with points lt 7 pt 10 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $26 : 1/0) with linespoints lt 8 pt 11 title 'T', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $26 : 1/0) with points lt 8 pt 11 notitle
unset output
reset
set terminal pngcairo size 720,480
set output 'scaling_calls.png'
set datafile separator ','
set key top left
set logscale xy
set xlabel 'joints n (lines: standard DH; points alone: modified DH)'
set grid
set xrange [1.8:26]
set xtics (2,3,4,6,8,10,12,16,20,24)
set ylabel 'ns per call'
set title 'Time per call (generated)'
set key top left maxrows 4
plot 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $19 : 1/0) with linespoints lt 1 pt 4 title 'FK', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $19 : 1/0) with points lt 1 pt 4 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $20 : 1/0) with linespoints lt 2 pt 5 title 'J', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $20 : 1/0) with points lt 2 pt 5 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $21 : 1/0) with linespoints lt 3 pt 6 title 'Jdot', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $21 : 1/0) with points lt 3 pt 6 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $22 : 1/0) with linespoints lt 4 pt 7 title 'M', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $22 : 1/0) with points lt 4 pt 7 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $23 : 1/0) with linespoints lt 5 pt 8 title 'C', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $23 : 1/0) with points lt 5 pt 8 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $24 : 1/0) with linespoints lt 6 pt 9 title 'g', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $24 : 1/0) with points lt 6 pt 9 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $25 : 1/0) with linespoints lt 7 pt 10 title 'tau', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $25 : 1/0) with points lt 7 pt 10 notitle, 'scaling.csv' every ::1 using 1:(strcol(2) eq 'standard' ? $26 : 1/0) with linespoints lt 8 pt 11 title 'T', 'scaling.csv' every ::1 using 1:(strcol(2) eq 'modified' ? $26 : 1/0) with points lt 8 pt 11 notitle
unset output
