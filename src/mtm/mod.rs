//! MTM-1 and MTM-UAS tables and motion-time calculation.
