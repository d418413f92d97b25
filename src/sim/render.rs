//! SVG renders of an episode (filled in below).
