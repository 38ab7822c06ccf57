//! The fixed GIF palette of arm animations: the drawing's colours and the anti-aliasing
//! ramps between them, with index lookup by exact colour and a nearest-colour table for
//! blends that fall between ramp steps. No per-frame quantization (NeuQuant was most of the
//! encode time where crates use it, and picks poor colours for thin lines).

use std::collections::HashMap;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU8, Ordering};

use plotters::style::RGBColor;

use crate::draw::style;

/// Index 0 is never drawn: it marks pixels unchanged from the previous frame.
pub(crate) const TRANSPARENT: u8 = 0;

/// Up to 256 colours and their lookup tables.
pub struct Palette {
    colors: Vec<[u8; 3]>,
    exact: HashMap<[u8; 3], u8>,
    /// Nearest colour of each 5-bit-per-channel cell, found on first use (0: not yet).
    /// Anti-aliased frames touch a few hundred of the 32 768 cells; filling all of them
    /// up front was an eighth of a short render.
    nearest: Vec<AtomicU8>,
}

/// Steps of a ramp from the background to a foreground colour, endpoints excluded.
const BACKGROUND_RAMP: usize = 30;
/// Steps of a ramp between two foreground colours (where lines cross the grid or each other).
const CROSS_RAMP: usize = 8;

impl Palette {
    /// The palette of arm animations, built once.
    pub fn arm() -> &'static Palette {
        static ARM: OnceLock<Palette> = OnceLock::new();
        ARM.get_or_init(|| {
            let foreground = [
                style::INK,
                style::ARM,
                style::MASS,
                style::TRAIL,
                style::GRID,
            ];
            let mut colors = vec![rgb(style::BACKGROUND)];
            colors.extend(foreground.iter().map(|&c| rgb(c)));
            for &color in &foreground {
                colors.extend(ramp(style::BACKGROUND, color, BACKGROUND_RAMP));
            }
            for (a, b) in [
                (style::GRID, style::INK),
                (style::GRID, style::ARM),
                (style::GRID, style::TRAIL),
                (style::ARM, style::TRAIL),
                (style::ARM, style::MASS),
                (style::TRAIL, style::MASS),
                (style::INK, style::ARM),
                (style::GHOST, style::ARM),
                (style::GHOST, style::MASS),
                (style::GHOST, style::GRID),
            ] {
                colors.extend(ramp(a, b, CROSS_RAMP));
            }
            Palette::new(colors)
        })
    }

    /// A palette of `colors` (at most 255) after the transparent entry; duplicates are
    /// dropped.
    pub fn new(colors: Vec<[u8; 3]>) -> Self {
        let mut unique: Vec<[u8; 3]> = vec![[255, 0, 255]];
        let mut exact = HashMap::new();
        for color in colors {
            if unique.len() == 256 {
                break;
            }
            if let std::collections::hash_map::Entry::Vacant(entry) = exact.entry(color) {
                entry.insert(unique.len() as u8);
                unique.push(color);
            }
        }
        let nearest = (0..1 << 15).map(|_| AtomicU8::new(0)).collect();
        Self {
            colors: unique,
            exact,
            nearest,
        }
    }

    /// The GIF colour table: 3 bytes per entry, padded to 256 entries.
    pub fn table(&self) -> Vec<u8> {
        let mut table: Vec<u8> = self.colors.iter().flatten().copied().collect();
        table.resize(256 * 3, 0);
        table
    }

    /// The entry of `color`: itself if it is in the palette, else the nearest.
    #[inline]
    pub fn index(&self, color: [u8; 3]) -> u8 {
        match self.exact.get(&color) {
            Some(&index) => index,
            None => {
                let cell = (usize::from(color[0] >> 3) << 10)
                    | (usize::from(color[1] >> 3) << 5)
                    | usize::from(color[2] >> 3);
                match self.nearest[cell].load(Ordering::Relaxed) {
                    0 => {
                        let centre = [
                            ((cell >> 10) as u8) << 3 | 4,
                            (((cell >> 5) & 31) as u8) << 3 | 4,
                            ((cell & 31) as u8) << 3 | 4,
                        ];
                        // The same answer whichever thread finds it first.
                        let found = closest(&self.colors, centre);
                        self.nearest[cell].store(found, Ordering::Relaxed);
                        found
                    }
                    found => found,
                }
            }
        }
    }

    /// The colour of entry `index`.
    pub fn color(&self, index: u8) -> [u8; 3] {
        self.colors[usize::from(index)]
    }

    /// Entries in use, the transparent one included.
    pub fn len(&self) -> usize {
        self.colors.len()
    }

    pub fn is_empty(&self) -> bool {
        self.colors.is_empty()
    }
}

fn rgb(color: RGBColor) -> [u8; 3] {
    [color.0, color.1, color.2]
}

/// `steps − 1` colours evenly between `a` and `b`, endpoints excluded.
fn ramp(a: RGBColor, b: RGBColor, steps: usize) -> impl Iterator<Item = [u8; 3]> {
    let (a, b) = (rgb(a), rgb(b));
    (1..steps).map(move |k| {
        let f = k as f64 / steps as f64;
        let mix =
            |i: usize| (f64::from(a[i]) + (f64::from(b[i]) - f64::from(a[i])) * f).round() as u8;
        [mix(0), mix(1), mix(2)]
    })
}

/// The entry nearest to `color` (squared RGB distance), never the transparent one.
fn closest(colors: &[[u8; 3]], color: [u8; 3]) -> u8 {
    let distance = |c: &[u8; 3]| -> i32 {
        (0..3)
            .map(|i| (i32::from(c[i]) - i32::from(color[i])).pow(2))
            .sum()
    };
    let mut best = 1;
    for (i, c) in colors.iter().enumerate().skip(1) {
        if distance(c) < distance(&colors[best]) {
            best = i;
        }
    }
    best as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawing_colours_map_to_themselves() {
        let palette = Palette::arm();
        assert!(palette.len() <= 256);
        for color in [
            style::BACKGROUND,
            style::INK,
            style::ARM,
            style::MASS,
            style::TRAIL,
            style::GRID,
        ] {
            let index = palette.index(rgb(color));
            assert_ne!(index, TRANSPARENT);
            assert_eq!(palette.color(index), rgb(color));
        }
    }

    #[test]
    fn every_ramp_fits_in_the_palette() {
        // Palette::new drops colours past 256: the last ramp must still be there.
        let palette = Palette::arm();
        assert!(palette.len() <= 256, "{}", palette.len());
        for color in ramp(style::GHOST, style::GRID, CROSS_RAMP) {
            assert_eq!(palette.color(palette.index(color)), color);
        }
    }

    #[test]
    fn blends_map_close_and_never_to_transparent() {
        let palette = Palette::arm();
        for alpha in 0..=20 {
            let f = f64::from(alpha) / 20.0;
            let blend = |a: u8, b: u8| (f64::from(a) * (1.0 - f) + f64::from(b) * f).round() as u8;
            let color = [
                blend(255, style::ARM.0),
                blend(255, style::ARM.1),
                blend(255, style::ARM.2),
            ];
            let index = palette.index(color);
            assert_ne!(index, TRANSPARENT);
            let got = palette.color(index);
            let error: i32 = (0..3)
                .map(|i| (i32::from(got[i]) - i32::from(color[i])).abs())
                .max()
                .unwrap();
            assert!(error <= 6, "{color:?} → {got:?}");
        }
        assert_ne!(palette.index([255, 0, 255]), TRANSPARENT);
    }
}
