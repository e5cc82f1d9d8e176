# Writes the XCDR1 twin of canyon.idl: every @appendable struct @final (XCDR1 serialises an
# appendable struct exactly as a final one, so the bytes on the wire are those an XCDR1 peer
# writes and expects), in module canyon_xcdr1 so that its C names do not clash with canyon's.
# cmake -DIN=canyon.idl -DOUT=canyon_xcdr1.idl -P final_idl.cmake
file(READ ${IN} idl)
string(REPLACE "@appendable" "@final" idl "${idl}")
string(REPLACE "module canyon {" "module canyon_xcdr1 {" idl "${idl}")
file(WRITE ${OUT} "${idl}")
