# DDS types (filled in by the server work).
