//! Path following, ramps and time integration against systems with known answers.

mod car;
mod critical;
mod errors;
mod fold;
mod normal_form;
mod search;
mod shooting;
mod shooting_car;
mod simulate;
mod subspace;
