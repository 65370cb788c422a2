//! Mode identification from an eigenvector: which bodies move (kinetic-energy
//! shares), frequency, damping ratio, and the kind of mode.

use serde::{Deserialize, Serialize};

use super::Eigenvalue;
use crate::car::state;
use crate::vehicle::VehicleParams;

/// Which group of bodies a mode lives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    /// Wheelsets and bogie frames carry most of the kinetic energy (bogie hunting).
    Bogie,
    /// The car body carries most of the kinetic energy (car-body hunting).
    CarBody,
    /// A system of wheelsets only (the oracle).
    Wheelset,
}

/// A body of a model for mode identification: its velocity states and the inertia of each.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeBody {
    pub name: String,
    pub group: ModeKind,
    /// (velocity state index, mass or moment of inertia).
    pub dofs: Vec<(usize, f64)>,
}

/// Share of the mode's kinetic energy in one body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyShare {
    pub body: String,
    pub share: f64,
}

/// A mode at one speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeShape {
    pub eigenvalue: Eigenvalue,
    /// Damped frequency, Hz.
    pub frequency_hz: f64,
    /// Damping ratio (negative when unstable).
    pub damping_ratio: f64,
    pub kind: ModeKind,
    /// Kinetic-energy shares ½ m |v|² of every body, summing to 1.
    pub participation: Vec<BodyShare>,
}

/// Identifies a mode from its eigenvalue and eigenvector.
pub fn identify(bodies: &[ModeBody], value: Eigenvalue, vector: &[(f64, f64)]) -> ModeShape {
    let energy: Vec<f64> = bodies
        .iter()
        .map(|b| {
            b.dofs
                .iter()
                .map(|&(i, m)| m * (vector[i].0.powi(2) + vector[i].1.powi(2)))
                .sum()
        })
        .collect();
    let total: f64 = energy.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let participation: Vec<BodyShare> = bodies
        .iter()
        .zip(&energy)
        .map(|(b, e)| BodyShare {
            body: b.name.clone(),
            share: e / total,
        })
        .collect();
    let group_share = |g: ModeKind| -> f64 {
        bodies
            .iter()
            .zip(&energy)
            .filter(|(b, _)| b.group == g)
            .map(|(_, e)| e / total)
            .sum()
    };
    let kind = [ModeKind::Bogie, ModeKind::CarBody, ModeKind::Wheelset]
        .into_iter()
        .max_by(|a, b| group_share(*a).total_cmp(&group_share(*b)))
        .unwrap_or(ModeKind::Bogie);
    ModeShape {
        eigenvalue: value,
        frequency_hz: value.frequency_hz(),
        damping_ratio: value.damping_ratio(),
        kind,
        participation,
    }
}

/// The bodies of the car: 4 wheelsets and 2 bogie frames (group `Bogie`), the car body.
pub fn car_bodies(p: &VehicleParams) -> Vec<ModeBody> {
    use state::*;
    let mut bodies = Vec::with_capacity(7);
    for i in 0..4 {
        bodies.push(ModeBody {
            name: format!("wheelset {}", i + 1),
            group: ModeKind::Bogie,
            dofs: vec![
                (velocity(wheelset_lateral(i)), p.wheelset.mass),
                (velocity(wheelset_yaw(i)), p.wheelset.yaw_inertia),
            ],
        });
    }
    let block = |start: usize, b: &crate::vehicle::BodyParams| {
        vec![
            (velocity(start + LATERAL), b.mass),
            (velocity(start + VERTICAL), b.mass),
            (velocity(start + ROLL), b.roll_inertia),
            (velocity(start + YAW), b.yaw_inertia),
            (velocity(start + PITCH), b.pitch_inertia),
        ]
    };
    for b in 0..2 {
        bodies.push(ModeBody {
            name: format!("bogie {}", b + 1),
            group: ModeKind::Bogie,
            dofs: block(bogie(b), &p.bogie),
        });
    }
    bodies.push(ModeBody {
        name: "car body".to_string(),
        group: ModeKind::CarBody,
        dofs: block(CAR_BODY, &p.car_body),
    });
    bodies
}
