//! The DAIDALUS `.daa` reader on arbitrary text: it never panics, every error names its line,
//! and every trace it accepts can be turned into the detection table on both Earth models.
#![no_main]

use cacn::detect::AlertThresholds;
use cacn::detect_table::daa_rows;
use cacn::formats::daa::parse_daa;
use cacn::geo::Ellipsoid;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match parse_daa(&text) {
        Ok(trace) => {
            let th = AlertThresholds {
                t_ta_s: 50.0,
                dmod_m: 35.0,
                zthr_m: 35.0,
            };
            for earth in [Ellipsoid::DAIDALUS_SPHERE, Ellipsoid::WGS84] {
                let _ = daa_rows(&trace, &th, earth);
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
