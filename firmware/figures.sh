#!/bin/sh
# firmware/figures.sh DIR TABLES.c W H NUM DEN: the figures of the README's low-end table from one firmware
# build and run (DIR holds fw.elf, fw_frame.o and run.log; TABLES.c is what emit-c wrote).
# Under -icount shift=6 one instruction takes 2^6 ns of virtual time, so instructions = ticks x
# (ns per timer tick) / 64 = ticks x NUM / DEN (40 / 64 for the MPS2's 25 MHz timer0, 125 / 128
# for the nRF51's 16 MHz TIMER0).
set -u
D=$1 T=$2 W=$3 H=$4 NUM=$5 DEN=$6
sec() { arm-none-eabi-size -A "$D/fw.elf" | awk -v s="$1" '$1 == s {print $2}'; }
log() { sed -n "s/^fw: $1 \([0-9]*\)$/\1/p" "$D/run.log"; }
# blob name and bytes from the emitted list: {"fx.d", LT_BLOB_U16, 12768u, {12768u, 1u}, tables_b22, 25536, NULL},
blobs=$(sed -n 's/^ *{"\([^"]*\)", [^{]*{[^}]*}, [a-z_0-9]*, \([0-9]*\), NULL},$/\1 \2/p' "$T")
env=$(echo "$blobs" | awk '$1 == "fx.env" || $1 == "fx.denv" {s += $2} END {print s + 0}')
tab=$(echo "$blobs" | awk '$1 != "fx.env" && $1 != "fx.denv" {s += $2} END {print s + 0}')
geo=$(arm-none-eabi-size -A "$D/fw_frame.o" | awk '$1 ~ /^\.rodata/ {s += $2} END {print s + 0}')
text=$(( $(sec .vectors) + $(sec .text) + $(sec .ARM.exidx) ))
rodata=$(sec .rodata)
other=$((rodata - env - tab - geo))
fb=$((W * H * 2)) vis=$((W * H * 12))
bss=$(( $(sec .bss) + $(sec .data) ))
stack=$(log "stack bytes") arena=$(log "arena bytes")
ticks=$(log "frame ticks") tr=$(log "raster ticks") tc=$(log "barycentrics ticks") ts=$(log "shade ticks")
tb=$(log "background ticks")
ns=$(log "shaded pixels") nf=$(log "fragments")
px=$((W * H))
insn() { echo $(( $1 * NUM / DEN )); }
I=$(insn "$ticks")
echo "figures ($(basename "$D"), chart ${W}x$H):"
echo "  flash: code $text B (.vectors .text .ARM.exidx), tables $tab B (D slices + material records), environment $env B"
echo "         (RGBM16 L_spec + L_ms/L_d maps), frame geometry $geo B (fw_frame.o), other constants $other B"
echo "  ram:   framebuffer $fb B (RGB565), depth + visibility $vis B (depth, draw, triangle: 3 x uint32 per pixel),"
echo "         stack $stack B used (high-water of 32768), arena $arena B (the tables' view), other .data/.bss $((bss - fb - vis - 65536)) B"
# the shading pass computes the barycentrics again: shading alone = shade - barycentrics
sh_=$(( $(insn "$ts") - $(insn "$tc") ))
echo "  insn:  frame $I (ticks $ticks x $NUM / $DEN; $(( I - $(insn "$tc") )) without the timing-only barycentrics pass),"
echo "         raster $(insn "$tr") ($nf fragments), per shaded pixel ($ns): $(( $(insn "$ts") / ns )) ="
echo "         $(( $(insn "$tc") / ns )) barycentrics + $(( sh_ / ns )) shading; background $(insn "$tb") = $(( $(insn "$tb") / (px - ns) )) per background pixel"
I=$(( I - $(insn "$tc") ))
echo "         $(( I / px )) per pixel of the frame (without the timing pass)"
echo "  ms at 100 MHz, one instruction per cycle (zero-wait-state memory): $(( I / 100000 )).$(( I / 10000 % 10 )) ms/frame"
