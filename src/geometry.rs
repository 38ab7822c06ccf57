//! Plane geometry every stage shares: a [`Rect`] with named sides (f64 logical pixels,
//! or whole device pixels as `Rect<u32>`), a [`Point`], a [`Size`], and the one rounding
//! from logical to device pixels ([`pixel_side`], [`pixel_size`]).
//!
//! y grows downwards, as in images: `top <= bottom`.

/// A rectangle by its sides; `T` is `f64` for logical pixels, `u32` or `usize` for whole
/// device pixels (the right and bottom sides excluded or included as the user says).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Rect<T = f64> {
    pub left: T,
    pub top: T,
    pub right: T,
    pub bottom: T,
}

/// A point, logical px (or m in the arm's own plane).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

/// A width and a height, logical px.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Size {
    pub width: f64,
    pub height: f64,
}

impl<T: Copy> Rect<T> {
    /// The rectangle with these sides.
    pub const fn new(left: T, top: T, right: T, bottom: T) -> Self {
        Self {
            left,
            top,
            right,
            bottom,
        }
    }

    /// The sides as `(left, top, right, bottom)`, to bind all four at once.
    pub fn sides(&self) -> (T, T, T, T) {
        (self.left, self.top, self.right, self.bottom)
    }

    /// Each side through `f` (left, top, right, bottom in turn).
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Rect<U> {
        Rect {
            left: f(self.left),
            top: f(self.top),
            right: f(self.right),
            bottom: f(self.bottom),
        }
    }
}

impl<T: Copy + std::ops::Sub<Output = T>> Rect<T> {
    /// `right − left`.
    pub fn width(&self) -> T {
        self.right - self.left
    }

    /// `bottom − top`.
    pub fn height(&self) -> T {
        self.bottom - self.top
    }
}

impl Rect<f64> {
    /// The rectangle at `(x, y)` of `size`.
    pub fn at(x: f64, y: f64, size: Size) -> Self {
        Self::new(x, y, x + size.width, y + size.height)
    }

    /// Its width and height.
    pub fn size(&self) -> Size {
        Size {
            width: self.width(),
            height: self.height(),
        }
    }

    /// Its centre.
    pub fn centre(&self) -> Point {
        Point {
            x: 0.5 * (self.left + self.right),
            y: 0.5 * (self.top + self.bottom),
        }
    }

    /// Whether `point` lies inside or on a side.
    pub fn contains(&self, point: Point) -> bool {
        (self.left..=self.right).contains(&point.x) && (self.top..=self.bottom).contains(&point.y)
    }

    /// Moved in by `by` on every side (out for a negative `by`).
    pub fn inset(&self, by: f64) -> Self {
        Self::new(
            self.left + by,
            self.top + by,
            self.right - by,
            self.bottom - by,
        )
    }

    /// The rectangle both hold: the inner of each pair of sides (inverted when they do not
    /// meet).
    pub fn intersection(&self, other: &Self) -> Self {
        Self::new(
            self.left.max(other.left),
            self.top.max(other.top),
            self.right.min(other.right),
            self.bottom.min(other.bottom),
        )
    }

    /// Moved by `dx` across and `dy` down.
    pub fn moved(&self, dx: f64, dy: f64) -> Self {
        Self::new(
            self.left + dx,
            self.top + dy,
            self.right + dx,
            self.bottom + dy,
        )
    }

    /// Every side times `factor` (logical to device px at a scale).
    pub fn scaled(&self, factor: f64) -> Self {
        Self::new(
            self.left * factor,
            self.top * factor,
            self.right * factor,
            self.bottom * factor,
        )
    }

    /// The smallest rectangle holding both.
    pub fn union(&self, other: &Self) -> Self {
        Self::new(
            self.left.min(other.left),
            self.top.min(other.top),
            self.right.max(other.right),
            self.bottom.max(other.bottom),
        )
    }

    /// Its area, 0 when a side is inverted.
    pub fn area(&self) -> f64 {
        self.width().max(0.0) * self.height().max(0.0)
    }
}

impl Rect<usize> {
    /// The smallest rectangle holding both.
    pub fn union(&self, other: &Self) -> Self {
        Self::new(
            self.left.min(other.left),
            self.top.min(other.top),
            self.right.max(other.right),
            self.bottom.max(other.bottom),
        )
    }
}

impl Point {
    /// The point `(x, y)`.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }
}

impl Size {
    /// The size `width × height`.
    pub const fn new(width: f64, height: f64) -> Self {
        Self { width, height }
    }
}

/// A side of `logical` px at `scale` device px per logical px, in whole device pixels:
/// rounded, at least 1. Every image, panel and MP4 check rounds through this.
pub fn pixel_side(logical: f64, scale: f64) -> u32 {
    (logical * scale).round().max(1.0) as u32
}

/// `logical` px moved to the nearest whole device pixel at `scale` device px per logical
/// px, in logical px again: where a cut between panels or a band lands on every scale.
pub fn on_device_pixel(logical: f64, scale: f64) -> f64 {
    (logical * scale).round() / scale
}

/// [`pixel_side`] of a width and a height.
pub fn pixel_size((width, height): (f64, f64), scale: f64) -> (u32, u32) {
    (pixel_side(width, scale), pixel_side(height, scale))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_sizes_and_rounding() {
        let r = Rect::new(10.0, 20.0, 110.0, 70.0);
        assert_eq!((r.width(), r.height()), (100.0, 50.0));
        assert_eq!(r.centre(), Point::new(60.0, 45.0));
        assert!(r.contains(Point::new(10.0, 70.0)));
        assert!(!r.contains(Point::new(9.9, 30.0)));
        assert_eq!(r.inset(5.0), Rect::new(15.0, 25.0, 105.0, 65.0));
        assert_eq!(r.sides(), (10.0, 20.0, 110.0, 70.0));
        assert_eq!(Rect::<u32>::new(1, 2, 5, 9).height(), 7);
        assert_eq!(pixel_side(350.39, 3.0), 1051);
        assert_eq!(pixel_side(0.1, 1.0), 1);
        assert_eq!(pixel_size((600.0, 400.5), 1.0), (600, 401));
    }
}
