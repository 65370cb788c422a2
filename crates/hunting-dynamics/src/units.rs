//! The one unit conversion the crate's edges need: speeds are m/s inside, km/h in the seed's
//! tables and at the command line.

/// One kilometre per hour in m/s (multiply km/h by it for m/s; divide m/s by it for km/h).
pub const KMH: f64 = 1.0 / 3.6;
