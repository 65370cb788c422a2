//! Integration tests of `hunting-sensitivity`: the estimators against functions with analytic
//! Sobol' indices (Ishigami, Sobol's g-function, a linear function), missing responses, the
//! narrowing of the intervals with N, and the sampling designs' defining properties.

mod common;
mod designs;
mod g_function;
mod ishigami;
mod linear;
mod missing;
