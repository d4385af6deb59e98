//! Which wide instructions this CPU has, for the batched code's run-time
//! dispatch (the `*_avx2`/`*_avx512` variants of one body).

/// The widest extension the batched code may use here.
#[derive(Clone, Copy)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) enum Wide {
    Avx512,
    Avx2,
    Baseline,
}

/// Detected once per call (std caches the CPU's answer).
pub(crate) fn wide() -> Wide {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx512f") {
            return Wide::Avx512;
        }
        if std::is_x86_feature_detected!("avx2") {
            return Wide::Avx2;
        }
    }
    Wide::Baseline
}
