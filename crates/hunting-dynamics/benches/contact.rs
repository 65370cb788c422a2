//! Criterion benchmark: one wheelset's contact evaluation (table lookup for both wheels, Hertz, Kalker, SHE creep forces).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hunting_dynamics::contact::{
    ContactGeometry, ContactMaterial, ContactTable, CreepLaw, Creepages, KalkerShe, TrackGeometry,
};

fn wheelset_contact(c: &mut Criterion) {
    let table = ContactTable::lma_60e1(&TrackGeometry::default()).unwrap();
    let law = KalkerShe::new(ContactMaterial::default());
    let creep = Creepages {
        longitudinal: 1e-3,
        lateral: -5e-4,
        spin: 0.02,
    };
    let mut y = 0.0f64;
    c.bench_function(
        "wheelset contact: table + Hertz + Kalker + SHE, both wheels",
        |b| {
            b.iter(|| {
                // Sweep y over ±8 mm so that lookups hit different cells.
                y = if y > 8e-3 { -8e-3 } else { y + 1.3e-5 };
                let s = table.at(black_box(y));
                let fl = law.forces(black_box(70e3), &s.left, &creep);
                let fr = law.forces(black_box(70e3), &s.right, &creep);
                black_box((fl, fr))
            })
        },
    );
    c.bench_function("table lookup only", |b| {
        b.iter(|| {
            y = if y > 8e-3 { -8e-3 } else { y + 1.3e-5 };
            black_box(table.at(black_box(y)))
        })
    });
    c.bench_function("build LMA/60E1 table", |b| {
        b.iter(|| black_box(ContactTable::lma_60e1(&TrackGeometry::default()).unwrap()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = wheelset_contact
}
criterion_main!(benches);
