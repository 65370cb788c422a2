//! Finite fields GF(p^k) with proper polynomial arithmetic, for building orthogonal arrays.
//!
//! An element of GF(p^k) is a polynomial of degree < k over GF(p), stored as the integer whose
//! base-p digits are its coefficients (digit 0 = constant term). Addition adds coefficients
//! mod p; multiplication multiplies the polynomials and reduces them modulo a monic irreducible
//! polynomial of degree k (Lidl & Niederreiter, *Finite Fields*, 1997, ch. 1–2). For k > 1 this
//! is not integer arithmetic mod p^k: Z/4, Z/8 and Z/9 are rings with zero divisors, not fields,
//! and arrays built on them are not orthogonal.

use crate::error::DesignError;

/// Monic irreducible polynomials used for the extension fields, coefficients from the constant
/// term up (the leading 1 included). Each is the conventional choice (Lidl & Niederreiter,
/// table C): GF(4) = GF(2)[x]/(x²+x+1), GF(8) = GF(2)[x]/(x³+x+1), GF(9) = GF(3)[x]/(x²+1).
/// Irreducibility is checked when the field is built (no roots and, for degree ≤ 3, that suffices).
const IRREDUCIBLE: &[(usize, usize, &[usize])] = &[
    (2, 2, &[1, 1, 1]),
    (2, 3, &[1, 1, 0, 1]),
    (3, 2, &[1, 0, 1]),
];

/// The field GF(q), q = p^k, with precomputed addition and multiplication tables.
#[derive(Debug, Clone)]
pub struct GaloisField {
    p: usize,
    k: usize,
    q: usize,
    add: Vec<usize>,
    mul: Vec<usize>,
}

impl GaloisField {
    /// Builds GF(q) for a prime q, or for q = 4, 8 or 9 (the extension fields the arrays need).
    pub fn new(q: usize) -> Result<Self, DesignError> {
        let (p, k) = prime_power(q).ok_or(DesignError::UnsupportedField { order: q })?;
        let modulus: Vec<usize> = if k == 1 {
            vec![0, 1]
        } else {
            IRREDUCIBLE
                .iter()
                .find(|(pp, kk, _)| *pp == p && *kk == k)
                .map(|(_, _, m)| m.to_vec())
                .ok_or(DesignError::UnsupportedField { order: q })?
        };
        let mut field = Self {
            p,
            k,
            q,
            add: vec![0; q * q],
            mul: vec![0; q * q],
        };
        for a in 0..q {
            for b in 0..q {
                let (da, db) = (field.digits(a), field.digits(b));
                let sum: Vec<usize> = da.iter().zip(&db).map(|(x, y)| (x + y) % p).collect();
                field.add[a * q + b] = field.number(&sum);
                field.mul[a * q + b] = field.number(&poly_mul_mod(&da, &db, &modulus, p));
            }
        }
        // Every nonzero element must have an inverse: this fails if the modulus is reducible.
        for a in 1..q {
            if !(1..q).any(|b| field.mul(a, b) == 1) {
                return Err(DesignError::UnsupportedField { order: q });
            }
        }
        Ok(field)
    }

    /// The number of elements q.
    pub fn order(&self) -> usize {
        self.q
    }

    /// The characteristic p.
    pub fn characteristic(&self) -> usize {
        self.p
    }

    /// The degree k of the extension over GF(p).
    pub fn degree(&self) -> usize {
        self.k
    }

    /// a + b.
    pub fn add(&self, a: usize, b: usize) -> usize {
        self.add[a * self.q + b]
    }

    /// a · b.
    pub fn mul(&self, a: usize, b: usize) -> usize {
        self.mul[a * self.q + b]
    }

    /// −a.
    pub fn neg(&self, a: usize) -> usize {
        (0..self.q).find(|&b| self.add(a, b) == 0).unwrap_or(0)
    }

    /// a − b.
    pub fn sub(&self, a: usize, b: usize) -> usize {
        self.add(a, self.neg(b))
    }

    /// a⁻¹, `None` for 0.
    pub fn inv(&self, a: usize) -> Option<usize> {
        (1..self.q).find(|&b| self.mul(a, b) == 1)
    }

    fn digits(&self, mut a: usize) -> Vec<usize> {
        let mut d = vec![0; self.k];
        for slot in d.iter_mut() {
            *slot = a % self.p;
            a /= self.p;
        }
        d
    }

    fn number(&self, digits: &[usize]) -> usize {
        digits.iter().rev().fold(0, |acc, &d| acc * self.p + d)
    }
}

/// (p, k) with q = p^k for a prime p, or `None`.
pub fn prime_power(q: usize) -> Option<(usize, usize)> {
    if q < 2 {
        return None;
    }
    let p = (2..=q).find(|d| q.is_multiple_of(*d))?;
    let (mut rest, mut k) = (q, 0);
    while rest.is_multiple_of(p) {
        rest /= p;
        k += 1;
    }
    (rest == 1).then_some((p, k))
}

/// (a · b) mod `modulus` over GF(p); `modulus` is monic, coefficients from the constant term up.
fn poly_mul_mod(a: &[usize], b: &[usize], modulus: &[usize], p: usize) -> Vec<usize> {
    let k = modulus.len() - 1;
    let mut prod = vec![0; a.len() + b.len()];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            prod[i + j] = (prod[i + j] + x * y) % p;
        }
    }
    // Long division by the monic modulus, highest degree first.
    for deg in (k..prod.len()).rev() {
        let c = prod[deg];
        if c != 0 {
            for (t, m) in modulus.iter().enumerate() {
                let idx = deg - k + t;
                prod[idx] = (prod[idx] + (p - c) * m) % p;
            }
        }
    }
    prod.truncate(k);
    prod.resize(k, 0);
    prod
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Field axioms checked exhaustively: the properties that Z/q fails for q = 4, 8, 9.
    fn check_field(q: usize) {
        let f = GaloisField::new(q).unwrap();
        for a in 0..q {
            assert_eq!(f.add(a, 0), a);
            assert_eq!(f.mul(a, 1), a);
            assert_eq!(f.add(a, f.neg(a)), 0);
            if a != 0 {
                assert_eq!(
                    f.mul(a, f.inv(a).unwrap()),
                    1,
                    "GF({q}): {a} has no inverse"
                );
            }
            for b in 0..q {
                assert_eq!(f.add(a, b), f.add(b, a));
                assert_eq!(f.mul(a, b), f.mul(b, a));
                if a != 0 && b != 0 {
                    assert_ne!(f.mul(a, b), 0, "GF({q}): zero divisor {a}·{b}");
                }
                for c in 0..q {
                    assert_eq!(f.mul(a, f.add(b, c)), f.add(f.mul(a, b), f.mul(a, c)));
                    assert_eq!(f.mul(a, f.mul(b, c)), f.mul(f.mul(a, b), c));
                    assert_eq!(f.add(a, f.add(b, c)), f.add(f.add(a, b), c));
                }
            }
        }
    }

    #[test]
    fn every_supported_field_satisfies_the_axioms() {
        for q in [2, 3, 4, 5, 7, 8, 9, 11] {
            check_field(q);
        }
    }

    #[test]
    fn gf4_is_not_integers_mod_4() {
        let f = GaloisField::new(4).unwrap();
        // x·x = x² = x + 1 (mod x² + x + 1): elements x = 2, x + 1 = 3.
        assert_eq!(f.mul(2, 2), 3);
        // 1 + 1 = 0 in characteristic 2, unlike 1 + 1 = 2 in Z/4.
        assert_eq!(f.add(1, 1), 0);
    }

    #[test]
    fn gf8_and_gf9_known_products() {
        let f8 = GaloisField::new(8).unwrap();
        // x · x² = x³ = x + 1 (mod x³ + x + 1): 2 · 4 = 3.
        assert_eq!(f8.mul(2, 4), 3);
        let f9 = GaloisField::new(9).unwrap();
        // x · x = x² = −1 = 2 (mod x² + 1): 3 · 3 = 2.
        assert_eq!(f9.mul(3, 3), 2);
        assert_eq!(f9.characteristic(), 3);
        assert_eq!(f9.degree(), 2);
    }

    #[test]
    fn orders_that_are_not_prime_powers_are_refused() {
        assert!(GaloisField::new(6).is_err());
        assert!(GaloisField::new(1).is_err());
        assert!(
            GaloisField::new(16).is_err(),
            "no irreducible polynomial tabulated for GF(16)"
        );
        assert_eq!(prime_power(49), Some((7, 2)));
    }
}
