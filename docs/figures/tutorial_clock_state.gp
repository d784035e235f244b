# The tutorial's clock from rest (docs/tutorial.md, section 3): x and v against time.
#   build/examples/tutorial/tutorial --csv clock.csv
#   gnuplot -e "csv='clock.csv'" docs/figures/tutorial_clock_state.gp > docs/figures/tutorial_clock_state.svg
if (!exists("csv")) csv = 'clock.csv'
set datafile separator ','
set terminal svg size 760,360 font 'Helvetica,12' background rgb 'white'
set grid
set key outside right
set xlabel 't [s]'
set ylabel 'x [m], v [m/s]'
set title 'the clock from x = 0.1 m at rest: a kick each time x = 0 is crossed going up'
plot csv every ::1 using 1:2 with lines lw 2 title 'x', \
     csv every ::1 using 1:3 with lines lw 1 title 'v'
