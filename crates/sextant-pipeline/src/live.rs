//! Live loops over an abstract byte source: decoding, the AHRS and GNSS/INS hooks, re-emission.
