//! The gates' nonlinearities, written so that loops over them vectorise: `exp` by range
//! reduction to a power of two and a degree-6 polynomial (relative error below 4e-7), then the
//! logistic function and `tanh` from it.

/// 1.5 * 2^23: adding and subtracting it rounds an f32 of magnitude below 2^22 to an integer.
const ROUND: f32 = 12_582_912.0;

/// ln 2 to 16 significant bits: n times it is exact for |n| < 256.
const LN2_HIGH: f32 = 0.693_145_75;

/// ln 2 minus [`LN2_HIGH`].
const LN2_LOW: f32 = 1.428_606_8e-6;

/// e^x for x in [-87, 88] (clamped outside), relative error below 4e-7.
#[inline(always)]
pub(crate) fn exp(x: f32) -> f32 {
    let x = x.clamp(-87.0, 88.0);
    // k = n + ROUND with n = round(x log2 e): n sits in k's low mantissa bits.
    let k = x * std::f32::consts::LOG2_E + ROUND;
    let n = k - ROUND;
    // r = x - n ln 2, in [-0.35, 0.35], with ln 2 split in two so that n ln 2 loses no bits;
    // then the Taylor series of e^r to r^6.
    let r = (x - n * LN2_HIGH) - n * LN2_LOW;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0))))));
    // 2^n from n's bits: integer operations only, so that loops of this vectorise.
    let biased = k.to_bits().wrapping_sub(ROUND.to_bits()).wrapping_add(127);
    p * f32::from_bits(biased << 23)
}

/// The logistic function 1 / (1 + e^-x).
#[inline(always)]
pub(crate) fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + exp(-x))
}

/// The hyperbolic tangent, as 2 sigmoid(2x) - 1.
#[inline(always)]
pub(crate) fn tanh(x: f32) -> f32 {
    2.0 / (1.0 + exp(-2.0 * x)) - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_is_accurate_over_its_range() {
        let mut worst = 0.0f64;
        for i in -8700..8800 {
            let x = i as f32 / 100.0;
            let rel = ((exp(x) as f64) - (x as f64).exp()).abs() / (x as f64).exp();
            worst = worst.max(rel);
        }
        assert!(worst < 4e-7, "worst relative error {worst}");
    }

    #[test]
    fn gates_match_the_library_functions() {
        for i in -2000..2000 {
            let x = i as f32 / 100.0;
            assert!((tanh(x) - x.tanh()).abs() < 3e-7, "tanh({x})");
            assert!(
                (sigmoid(x) - 1.0 / (1.0 + (-x).exp())).abs() < 2e-7,
                "sigmoid({x})"
            );
        }
        assert_eq!((tanh(100.0), tanh(-100.0)), (1.0, -1.0));
        assert!(sigmoid(-100.0) < 1e-30 && sigmoid(100.0) == 1.0);
    }
}
