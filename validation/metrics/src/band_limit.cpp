#include "railvib/metrics/band_limit.hpp"

#include <array>
#include <complex>

#include "railvib/common/fft.hpp"

namespace railvib::metrics {

double energy_share_between(const std::vector<double>& v, double dt_s, double lo_hz, double hi_hz) {
  if (v.size() < 2) return 0.0;
  const Spectrum s = real_fourier_transform(v, dt_s);
  double all = 0.0, inside = 0.0;
  const std::size_t last = s.value.size() - 1;
  for (std::size_t k = 0; k <= last; ++k) {
    // One-sided spectrum: a line between DC and Nyquist stands for two lines of the full DFT.
    const bool single = k == 0 || (v.size() % 2 == 0 && k == last);
    const double e = (single ? 1.0 : 2.0) * std::norm(s.value[k]);
    all += e;
    if (s.frequency_hz[k] >= lo_hz && s.frequency_hz[k] <= hi_hz) inside += e;
  }
  return all > 0.0 ? inside / all : 0.0;
}

std::vector<RolloffShare> rolloff_shares(const std::vector<ReceiverRecord>& records, double band_limit_hz) {
  std::vector<RolloffShare> shares;
  for (const ReceiverRecord& r : records) {
    RolloffShare worst{r.name, 'x', -1.0};
    const std::array<const std::vector<double>*, 3> components{&r.vx_m_per_s, &r.vy_m_per_s, &r.vz_m_per_s};
    for (std::size_t c = 0; c < 3; ++c) {
      const double share = energy_share_between(*components[c], r.dt_s, 0.8 * band_limit_hz, band_limit_hz);
      if (share > worst.share) worst = {r.name, "xyz"[c], share};
    }
    shares.push_back(worst);
  }
  return shares;
}

}  // namespace railvib::metrics
