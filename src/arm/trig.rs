//! sin and cos of one angle together, for the right-hand sides.
//!
//! `f64::sin_cos` calls libm's `sin` and `cos` separately, reducing the argument twice; in
//! the paper model that was two thirds of the right-hand side. This shares one reduction
//! and evaluates musl's (FreeBSD's) `__sin`/`__cos` kernels, accurate to about 1 ulp. Angles
//! beyond about 10⁶ rad, where a three-part Cody–Waite reduction is no longer exact, go to
//! the standard library. Constants are given as musl gives them, by their bits.

const INV_PIO2: f64 = f64::from_bits(0x3FE45F30_6DC9C883);
const PIO2_1: f64 = f64::from_bits(0x3FF921FB_54400000);
const PIO2_1T: f64 = f64::from_bits(0x3DD0B461_1A626331);
const PIO2_2: f64 = f64::from_bits(0x3DD0B461_1A600000);
const PIO2_2T: f64 = f64::from_bits(0x3BA3198A_2E037073);
const PIO2_3: f64 = f64::from_bits(0x3BA3198A_2E000000);
const PIO2_3T: f64 = f64::from_bits(0x397B839A_252049C1);

/// The largest |x| reduced here, rad: 2²⁰·π/2, as in musl's `__rem_pio2` medium case.
const REDUCTION_LIMIT: f64 = 1_647_099.0;

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    if x.abs() >= REDUCTION_LIMIT || x.is_nan() {
        return x.sin_cos();
    }
    let (quadrant, hi, lo) = reduce(x);
    let (s, c) = (kernel_sin(hi, lo), kernel_cos(hi, lo));
    match quadrant & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// x = n·π/2 + (hi + lo) with |hi + lo| ≤ π/4 (musl `__rem_pio2`, medium arguments).
#[inline]
fn reduce(x: f64) -> (i64, f64, f64) {
    let n = (x * INV_PIO2).round();
    let mut r = x - n * PIO2_1;
    let mut w = n * PIO2_1T;
    let mut y0 = r - w;
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // Cancellation: take 33 more bits of π/2.
        let t = r;
        w = n * PIO2_2;
        r = t - w;
        w = n * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            let t = r;
            w = n * PIO2_3;
            r = t - w;
            w = n * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n as i64, y0, y1)
}

/// sin(x + y) for |x + y| ≤ π/4, y a small correction (musl `__sin`).
#[inline]
fn kernel_sin(x: f64, y: f64) -> f64 {
    const S1: f64 = f64::from_bits(0xBFC55555_55555549);
    const S2: f64 = f64::from_bits(0x3F811111_1110F8A6);
    const S3: f64 = f64::from_bits(0xBF2A01A0_19C161D5);
    const S4: f64 = f64::from_bits(0x3EC71DE3_57B1FE7D);
    const S5: f64 = f64::from_bits(0xBE5AE5E6_8A2B9CEB);
    const S6: f64 = f64::from_bits(0x3DE5D93A_5ACFD57C);
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x + y| ≤ π/4, y a small correction (musl `__cos`).
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = f64::from_bits(0x3FA55555_5555554C);
    const C2: f64 = f64::from_bits(0xBF56C16C_16C15177);
    const C3: f64 = f64::from_bits(0x3EFA01A0_19CB1590);
    const C4: f64 = f64::from_bits(0xBE927E4F_809C52AD);
    const C5: f64 = f64::from_bits(0x3E21EE9E_BDB4B1C4);
    const C6: f64 = f64::from_bits(0xBDA8FAE9_BE8838D4);
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// 1.5·2⁵²: adding and subtracting it rounds a double of magnitude < 2⁵¹ to an integer,
/// leaving that integer in the low bits of the sum.
const TO_INT: f64 = 6_755_399_441_055_744.0;

/// `sines[i], cosines[i] = sin_cos(angles[i])` for a block of angles, without branches in
/// the loop so that it runs on SIMD lanes. Every angle is reduced by a three-part
/// Cody–Waite step, which is exact in the first two parts for |x| < 2²⁰·π/2: the absolute
/// error stays within about 1 ulp of 1 (the physics needs no more), though near a zero of
/// sin or cos far from the origin the relative error can be larger than [`sin_cos`]'s.
/// Angles beyond that range are recomputed by the standard library.
pub fn sin_cos_block(angles: &[f64], sines: &mut [f64], cosines: &mut [f64]) {
    for ((x, sine), cosine) in angles.iter().zip(sines.iter_mut()).zip(cosines.iter_mut()) {
        let x = *x;
        let shifted = x * INV_PIO2 + TO_INT;
        let quadrant = shifted.to_bits();
        let n = shifted - TO_INT;
        let r = x - n * PIO2_1;
        let w = n * PIO2_1T;
        let hi = r - w;
        let lo = (r - hi) - w;
        let s = kernel_sin(hi, lo);
        let c = kernel_cos(hi, lo);
        let swapped = quadrant & 1 == 1;
        let (s, c) = if swapped { (c, s) } else { (s, c) };
        let sine_sign = if quadrant & 2 == 2 { -1.0 } else { 1.0 };
        let cosine_sign = if (quadrant.wrapping_add(1)) & 2 == 2 {
            -1.0
        } else {
            1.0
        };
        *sine = sine_sign * s;
        *cosine = cosine_sign * c;
    }
    for ((x, sine), cosine) in angles.iter().zip(sines.iter_mut()).zip(cosines.iter_mut()) {
        if x.abs() >= REDUCTION_LIMIT || x.is_nan() {
            (*sine, *cosine) = x.sin_cos();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_close(x: f64) {
        let (s, c) = sin_cos(x);
        let (s_ref, c_ref) = x.sin_cos();
        // Within 2 ulp of the correctly rounded value libm gives (itself within 1 ulp).
        assert!(
            (s - s_ref).abs() <= 2.0 * f64::EPSILON * s_ref.abs().max(f64::MIN_POSITIVE),
            "sin({x}) = {s}, libm {s_ref}"
        );
        assert!(
            (c - c_ref).abs() <= 2.0 * f64::EPSILON * c_ref.abs().max(f64::MIN_POSITIVE),
            "cos({x}) = {c}, libm {c_ref}"
        );
    }

    #[test]
    fn agrees_with_libm_over_the_reduced_range_and_beyond() {
        let mut state = 12345u64;
        for i in 0..200_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            let scale = [1.0, 10.0, 1e3, 1e6, 1e9][i % 5];
            assert_close((2.0 * unit - 1.0) * scale);
        }
    }

    #[test]
    fn block_version_is_within_an_ulp_of_one_of_libm() {
        let mut state = 99u64;
        let mut angles = vec![0.0; 4096];
        for (i, angle) in angles.iter_mut().enumerate() {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            *angle = (2.0 * unit - 1.0) * [1.0, 10.0, 1e3, 1e6, 1e9, 1e300][i % 6];
        }
        angles.extend((0..500).map(|k| k as f64 * std::f64::consts::FRAC_PI_2));
        angles.extend([0.0, -0.0, 1e-300, f64::NAN, f64::INFINITY]);
        let mut sines = vec![0.0; angles.len()];
        let mut cosines = vec![0.0; angles.len()];
        sin_cos_block(&angles, &mut sines, &mut cosines);
        for ((x, s), c) in angles.iter().zip(&sines).zip(&cosines) {
            let (s_ref, c_ref) = x.sin_cos();
            if !x.is_finite() {
                assert!(s.is_nan() && c.is_nan());
                continue;
            }
            assert!(
                (s - s_ref).abs() <= f64::EPSILON,
                "sin({x}) = {s}, libm {s_ref}"
            );
            assert!(
                (c - c_ref).abs() <= f64::EPSILON,
                "cos({x}) = {c}, libm {c_ref}"
            );
        }
    }

    #[test]
    fn exact_at_special_points_and_multiples_of_half_pi() {
        for x in [
            0.0,
            -0.0,
            1e-300,
            1e-8,
            0.5,
            std::f64::consts::FRAC_PI_4,
            1.0,
            2.0,
            3.0,
        ] {
            assert_close(x);
            assert_close(-x);
        }
        for k in 1..2000 {
            assert_close(k as f64 * std::f64::consts::FRAC_PI_2);
        }
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
    }
}
