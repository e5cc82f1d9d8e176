# Gives the generated XCDR1 twin types canyon's own type names ("canyon::v1::ImuSample"), the names
# a peer's types have (DDS matches a peer that sends no type information by type name).
# cmake -DFILE=canyon_xcdr1.c -P type_names.cmake
file(READ ${FILE} c)
string(REPLACE "\"canyon_xcdr1::v1::" "\"canyon::v1::" c "${c}")
file(WRITE ${FILE} "${c}")
