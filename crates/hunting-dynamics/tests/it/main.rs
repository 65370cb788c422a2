//! Integration tests of `hunting-dynamics`, one binary (modules per concept).

mod nonlinear;
