#include "shoring_nav/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace shoring_nav {

namespace {
void checkRange(const char* name, double value, double low, double high, bool open_low = false) {
  if (!std::isfinite(value) || value < low || value > high || (open_low && value == low)) {
    std::ostringstream text;
    text << "particle filter: " << name << " is " << value << ", not a finite number in "
         << (open_low ? "(" : "[") << low << ", " << high << "]";
    throw std::invalid_argument(text.str());
  }
}
}  // namespace

void checkParticleFilterParams(const ParticleFilterParams& p) {
  checkRange("min_particles", p.min_particles, 1, kMaxParticles);
  checkRange("max_particles", p.max_particles, p.min_particles, kMaxParticles);
  checkRange("kld_err", p.kld_err, 0.0, 1.0, true);
  checkRange("kld_z", p.kld_z, 0.0, 1.0, true);
  checkRange("update_min_d", p.update_min_d, 0.0, 100.0);
  checkRange("update_min_a", p.update_min_a, 0.0, 2 * M_PI);
  checkRange("resample_interval", p.resample_interval, 1, 1000);
  checkRange("odom_alpha1", p.odom_alpha1, 0.0, 10.0);
  checkRange("odom_alpha2", p.odom_alpha2, 0.0, 10.0);
  checkRange("odom_alpha3", p.odom_alpha3, 0.0, 10.0);
  checkRange("odom_alpha4", p.odom_alpha4, 0.0, 10.0);
  checkRange("laser_z_hit", p.laser_z_hit, 0.0, 1.0);
  checkRange("laser_z_rand", p.laser_z_rand, 0.0, 1.0);
  checkRange("laser_z_hit + laser_z_rand", p.laser_z_hit + p.laser_z_rand, 0.0, 2.0, true);
  checkRange("laser_sigma_hit", p.laser_sigma_hit, 0.0, 10.0, true);
  checkRange("laser_likelihood_max_dist", p.laser_likelihood_max_dist, 0.0, 100.0, true);
  checkRange("laser_max_beams", p.laser_max_beams, 1, 100000);
  checkRange("bin_size_xy_m", p.bin_size_xy_m, 0.0, 100.0, true);
  checkRange("bin_size_yaw_rad", p.bin_size_yaw_rad, 0.0, 2 * M_PI, true);
}

ParticleFilter::ParticleFilter(const OccupancyMap& map, const ParticleFilterParams& params,
                               unsigned seed)
    : map_(map), params_(params), rng_(seed) {
  checkParticleFilterParams(params_);
  buildLikelihoodField();
}

void ParticleFilter::buildLikelihoodField() {
  // Distances to the nearest occupied cell up to laser_likelihood_max_dist, stamped from the
  // boundary of every obstacle (only boundary cells can be nearest, see the inflation layer).
  const int w = map_.width, h = map_.height;
  const double res = map_.resolution_m, max_d = params_.laser_likelihood_max_dist;
  distance_m_.assign(std::size_t(w) * h, static_cast<float>(max_d));
  const int r = static_cast<int>(std::ceil(max_d / res));
  auto occ = [&](int x, int y) { return map_.at(x, y) >= 65; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!occ(x, y)) continue;
      const bool boundary = (x > 0 && !occ(x - 1, y)) || (x + 1 < w && !occ(x + 1, y)) ||
                            (y > 0 && !occ(x, y - 1)) || (y + 1 < h && !occ(x, y + 1));
      if (!boundary) {
        distance_m_[std::size_t(y) * w + x] = 0.0f;
        continue;
      }
      for (int ty = std::max(0, y - r); ty < std::min(h, y + r + 1); ++ty) {
        for (int tx = std::max(0, x - r); tx < std::min(w, x + r + 1); ++tx) {
          float& d = distance_m_[std::size_t(ty) * w + tx];
          d = std::min(d, static_cast<float>(std::hypot(tx - x, ty - y) * res));
        }
      }
    }
  }
}

double ParticleFilter::likelihoodDistance(double x, double y) const {
  const double fx = (x - map_.origin_x_m) / map_.resolution_m;
  const double fy = (y - map_.origin_y_m) / map_.resolution_m;
  if (fx < 0 || fy < 0 || fx >= map_.width || fy >= map_.height) {
    return params_.laser_likelihood_max_dist;
  }
  return distance_m_[std::size_t(fy) * map_.width + std::size_t(fx)];
}

void ParticleFilter::initialize(const Pose2D& mean, double std_x_m, double std_y_m,
                                double std_yaw_rad) {
  checkRange("initial pose x", mean.x, -1e6, 1e6);
  checkRange("initial pose y", mean.y, -1e6, 1e6);
  checkRange("initial pose yaw", mean.yaw, -1e6, 1e6);
  checkRange("initial standard deviation of x", std_x_m, 0.0, 1e6);
  checkRange("initial standard deviation of y", std_y_m, 0.0, 1e6);
  checkRange("initial standard deviation of yaw", std_yaw_rad, 0.0, 1e6);
  std::normal_distribution<double> nx(0.0, std_x_m), ny(0.0, std_y_m), nyaw(0.0, std_yaw_rad);
  const int n = params_.adaptive ? params_.max_particles / 2 : params_.max_particles;
  particles_.assign(std::max(n, params_.min_particles), Particle{});
  for (Particle& p : particles_) {
    p.pose = {mean.x + nx(rng_), mean.y + ny(rng_), normalizeAngle(mean.yaw + nyaw(rng_))};
    p.weight = 1.0 / particles_.size();
  }
  force_update_ = true;
  updates_since_resample_ = 0;
}

void ParticleFilter::motionUpdate(const Pose2D& from, const Pose2D& to) {
  // Thrun et al., sample_motion_model_odometry, with AMCL's handling of backward motion.
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double trans = std::hypot(dx, dy);
  const double rot1 = trans < 0.01 ? 0.0 : normalizeAngle(std::atan2(dy, dx) - from.yaw);
  const double rot2 = normalizeAngle(to.yaw - from.yaw - rot1);
  auto fold = [](double a) { return std::min(std::abs(a), std::abs(normalizeAngle(M_PI - a))); };
  const double r1n = fold(rot1), r2n = fold(rot2);
  const double a1 = params_.odom_alpha1, a2 = params_.odom_alpha2, a3 = params_.odom_alpha3,
               a4 = params_.odom_alpha4;
  std::normal_distribution<double> unit(0.0, 1.0);
  for (Particle& p : particles_) {
    const double rot1_hat = rot1 - std::sqrt(a1 * r1n * r1n + a2 * trans * trans) * unit(rng_);
    const double trans_hat =
        trans - std::sqrt(a3 * trans * trans + a4 * (r1n * r1n + r2n * r2n)) * unit(rng_);
    const double rot2_hat = rot2 - std::sqrt(a1 * r2n * r2n + a2 * trans * trans) * unit(rng_);
    p.pose.x += trans_hat * std::cos(p.pose.yaw + rot1_hat);
    p.pose.y += trans_hat * std::sin(p.pose.yaw + rot1_hat);
    p.pose.yaw = normalizeAngle(p.pose.yaw + rot1_hat + rot2_hat);
  }
}

void ParticleFilter::sensorUpdate(const LaserScan& scan) {
  const std::size_t n = scan.ranges_m.size();
  if (n == 0) return;
  const std::size_t step = std::max<std::size_t>(1, n / std::max(1, params_.laser_max_beams));
  const double z_hit = params_.laser_z_hit, z_rand = params_.laser_z_rand;
  const double denom = 2.0 * params_.laser_sigma_hit * params_.laser_sigma_hit;
  const double rand_term = z_rand / scan.range_max_m;
  double total = 0.0;
  for (Particle& p : particles_) {
    const double c = std::cos(p.pose.yaw), s = std::sin(p.pose.yaw);
    const double sx = p.pose.x + c * scan.sensor_pose.x - s * scan.sensor_pose.y;
    const double sy = p.pose.y + s * scan.sensor_pose.x + c * scan.sensor_pose.y;
    const double syaw = p.pose.yaw + scan.sensor_pose.yaw;
    double likelihood = 1.0;
    for (std::size_t i = 0; i < n; i += step) {
      const double r = scan.ranges_m[i];
      if (!std::isfinite(r) || r >= scan.range_max_m || r < scan.range_min_m) continue;
      const double a = syaw + scan.angle_min_rad + i * scan.angle_increment_rad;
      const double z = likelihoodDistance(sx + r * std::cos(a), sy + r * std::sin(a));
      const double pz = z_hit * std::exp(-z * z / denom) + rand_term;
      likelihood += pz * pz * pz;  // AMCL's ad-hoc combination of beams
    }
    p.weight *= likelihood;
    total += p.weight;
  }
  if (total <= 0.0 || !std::isfinite(total)) {
    for (Particle& p : particles_) p.weight = 1.0 / particles_.size();
    return;
  }
  for (Particle& p : particles_) p.weight /= total;
}

int ParticleFilter::kldLimit(int bins) const {
  if (bins <= 1) return params_.max_particles;
  const double k = bins - 1;
  const double b = 2.0 / (9.0 * k);
  const double x = 1.0 - b + std::sqrt(b) * params_.kld_z;
  const int n = static_cast<int>(std::ceil(k / (2.0 * params_.kld_err) * x * x * x));
  return std::clamp(n, params_.min_particles, params_.max_particles);
}

void ParticleFilter::resample() {
  // Draws from the cumulative weights; with adaptive sampling it stops as soon as the sample
  // count reaches the KLD bound for the number of histogram bins filled so far.
  std::vector<double> cumulative(particles_.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) cumulative[i] = (acc += particles_[i].weight);
  std::uniform_real_distribution<double> uniform(0.0, acc);
  std::vector<Particle> next;
  next.reserve(params_.max_particles);
  std::set<std::tuple<int, int, int>> bins;
  while (static_cast<int>(next.size()) < params_.max_particles) {
    const double u = uniform(rng_);
    const std::size_t i = std::min<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin(),
        particles_.size() - 1);
    next.push_back({particles_[i].pose, 1.0});
    const Pose2D& q = particles_[i].pose;
    bins.insert({static_cast<int>(std::floor(q.x / params_.bin_size_xy_m)),
                 static_cast<int>(std::floor(q.y / params_.bin_size_xy_m)),
                 static_cast<int>(std::floor(q.yaw / params_.bin_size_yaw_rad))});
    if (params_.adaptive && static_cast<int>(next.size()) >= kldLimit(bins.size())) break;
  }
  for (Particle& p : next) p.weight = 1.0 / next.size();
  particles_.swap(next);
}

bool ParticleFilter::update(const Pose2D& odom_pose, const LaserScan& scan) {
  if (particles_.empty()) return false;
  if (!have_odom_) {
    last_odom_ = odom_pose;
    have_odom_ = true;
    if (!force_update_) return false;
  }
  const double moved = distance(odom_pose, last_odom_);
  const double turned = std::abs(normalizeAngle(odom_pose.yaw - last_odom_.yaw));
  if (!force_update_ && moved < params_.update_min_d && turned < params_.update_min_a) {
    return false;
  }
  force_update_ = false;
  motionUpdate(last_odom_, odom_pose);
  last_odom_ = odom_pose;
  sensorUpdate(scan);
  if (++updates_since_resample_ >= params_.resample_interval) {
    updates_since_resample_ = 0;
    resample();
  }
  return true;
}

Pose2D ParticleFilter::estimate() const {
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0, total = 0.0;
  for (const Particle& p : particles_) {
    x += p.weight * p.pose.x;
    y += p.weight * p.pose.y;
    c += p.weight * std::cos(p.pose.yaw);
    s += p.weight * std::sin(p.pose.yaw);
    total += p.weight;
  }
  if (total <= 0.0) return {};
  return {x / total, y / total, std::atan2(s, c)};
}

std::vector<double> ParticleFilter::covariance() const {
  const Pose2D m = estimate();
  std::vector<double> cov(9, 0.0);
  double total = 0.0;
  for (const Particle& p : particles_) {
    const double d[3] = {p.pose.x - m.x, p.pose.y - m.y, normalizeAngle(p.pose.yaw - m.yaw)};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) cov[i * 3 + j] += p.weight * d[i] * d[j];
    total += p.weight;
  }
  if (total > 0.0)
    for (double& v : cov) v /= total;
  return cov;
}

}  // namespace shoring_nav
