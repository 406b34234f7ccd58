//! Files of other tools, read as cacn's own: BlueSky scenarios ([`bluesky`], `.scn`) and
//! DAIDALUS traces ([`daa`], `.daa`). Each reader names every problem with its line.

pub mod bluesky;
pub mod daa;
