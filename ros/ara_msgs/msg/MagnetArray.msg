# One magnet array as its controller (the microcontroller's) reports it (ara::hal::MagnetReading).
Header header
string foot                   # a or b
string target                 # control::MagnetMode: touched, untouched, released
string status                 # control::MagnetStatus
string fault                  # control::MagnetFault (none when healthy)
float64 gap_left              # m, the left distance sensor (NaN out of range)
float64 gap_right             # m
