//! Colours, line styles and point markers of the pictures.

/// A colour, as red, green and blue from 0 to 255.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Black.
    pub const BLACK: Self = Self(0, 0, 0);
    /// The grey of the vector-field arrows.
    pub const GREY: Self = Self(160, 160, 160);
    /// The light grey of the energy level sets.
    pub const LIGHT_GREY: Self = Self(190, 190, 190);
    /// Okabe-Ito blue.
    pub const BLUE: Self = Self(0, 114, 178);
    /// Okabe-Ito orange.
    pub const ORANGE: Self = Self(230, 159, 0);
    /// Okabe-Ito bluish green.
    pub const GREEN: Self = Self(0, 158, 115);
    /// Okabe-Ito reddish purple.
    pub const PURPLE: Self = Self(204, 121, 167);
    /// Okabe-Ito sky blue.
    pub const SKY_BLUE: Self = Self(86, 180, 233);
    /// Okabe-Ito vermilion, the colour of separatrices.
    pub const VERMILION: Self = Self(213, 94, 0);
    /// Okabe-Ito yellow.
    pub const YELLOW: Self = Self(240, 228, 66);
}

/// The colours given to successive lines and point groups: the Okabe-Ito palette, which readers with the common
/// forms of colour blindness can tell apart, without vermilion (kept for separatrices) and yellow (too pale on
/// white).
pub const PALETTE: [Rgb; 5] = [Rgb::BLUE, Rgb::GREEN, Rgb::PURPLE, Rgb::ORANGE, Rgb::SKY_BLUE];

/// The `i`-th colour of [`PALETTE`], cycling.
#[must_use]
pub fn palette(i: usize) -> Rgb {
    PALETTE[i % PALETTE.len()]
}

/// How a line is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineStyle {
    /// The colour.
    pub colour: Rgb,
    /// The width in pixels of a PNG at its nominal size (SVG user units).
    pub width: f64,
    /// Whether the line is dashed.
    pub dashed: bool,
}

impl LineStyle {
    /// A solid line.
    #[must_use]
    pub const fn solid(colour: Rgb, width: f64) -> Self {
        Self { colour, width, dashed: false }
    }

    /// A dashed line.
    #[must_use]
    pub const fn dashed(colour: Rgb, width: f64) -> Self {
        Self { colour, width, dashed: true }
    }
}

/// The shape of a point marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Marker {
    /// A filled disc, for example a stable equilibrium.
    Dot,
    /// An open circle on a white disc, for example a saddle.
    Ring,
    /// A diagonal cross.
    Cross,
    /// A filled square.
    Square,
}

/// How points are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarkerStyle {
    /// The shape.
    pub marker: Marker,
    /// The colour.
    pub colour: Rgb,
    /// The radius in pixels of a PNG at its nominal size (SVG user units).
    pub size: f64,
}

impl MarkerStyle {
    /// A marker of `shape`, `colour` and radius `size`.
    #[must_use]
    pub const fn new(marker: Marker, colour: Rgb, size: f64) -> Self {
        Self { marker, colour, size }
    }
}
