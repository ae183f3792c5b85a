#include "tests/pipeline/brdf/models.h"

#include <cmath>
#include <sstream>

#include "pipeline/brdf/lambert.h"
#include "pipeline/brdf/metallic_roughness.h"
#include "pipeline/brdf/mr_lobes.h"
#include "pipeline/brdf/phong.h"

namespace trillium::testing {
namespace {

template <class M>
ModelCase wrap(std::string name, M m, bool peak, bool conserving, double radius = 0.0) {
  ModelCase c;
  c.name = std::move(name);
  c.eval = [m](const glm::dvec3& wo, const glm::dvec3& wi) { return glm::dvec3(m.eval(wo, wi)); };
  c.sample = [m](const glm::dvec3& wo, double ul, const glm::dvec2& u) {
    return m.sample(wo, ul, u);
  };
  c.pdf = [m](const glm::dvec3& wo, const glm::dvec3& wi) { return m.pdf(wo, wi); };
  c.has_specular_peak = peak;
  c.energy_conserving = conserving;
  c.lobe_radius = peak ? radius : 0.0;
  return c;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

glm::dvec3 view_direction(double theta_deg, double phi) {
  const double t = theta_deg * brdf::kPi / 180.0;
  return {std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t)};
}

std::vector<ModelCase> all_models(const std::vector<double>& roughnesses) {
  std::vector<ModelCase> out;
  out.push_back(wrap("lambert", brdf::Lambert{glm::dvec3(1.0)}, false, true));
  for (double r : roughnesses) {
    const std::string rs = fmt(r);
    // GGX: wi strays about 2 alpha from the mirror direction per unit of tan(theta_h) / alpha;
    // 12 alpha keeps all but a fraction ~(1/6)^2 of the lobe.
    const double ggx_radius = 12.0 * brdf::alpha_from_roughness(r);
    struct GgxOnly {
      brdf::Ggx g;
      double eval(const glm::dvec3& wo, const glm::dvec3& wi) const { return g.specular(wo, wi); }
      brdf::Sample sample(const glm::dvec3& wo, double, const glm::dvec2& u) const {
        return g.sample(wo, u);
      }
      double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const { return g.pdf(wo, wi); }
    };
    out.push_back(wrap("ggx(r=" + rs + ")", GgxOnly{brdf::Ggx(brdf::alpha_from_roughness(r))}, true,
                       true, ggx_radius));
    for (double m : {0.0, 0.5, 1.0}) {
      // The dielectric of the specification is not energy conserving at grazing views.
      out.push_back(wrap("mr(b=1,m=" + fmt(m) + ",r=" + rs + ")",
                         brdf::MetallicRoughness(glm::dvec3(1.0), m, r), true, m == 1.0,
                         ggx_radius));
    }
    out.push_back(wrap("mr(b=(0.9,0.5,0.1),m=0.3,r=" + rs + ")",
                       brdf::MetallicRoughness(glm::dvec3(0.9, 0.5, 0.1), 0.3, r), true, false,
                       ggx_radius));
    for (brdf::MrLobe l : brdf::kMrLobes) {
      struct Lobe {
        brdf::MrLobeBrdf p;
        double eval(const glm::dvec3& wo, const glm::dvec3& wi) const { return p.eval(wo, wi); }
        brdf::Sample sample(const glm::dvec3& wo, double, const glm::dvec2& u) const {
          return p.sample(wo, u);
        }
        double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const { return p.pdf(wo, wi); }
      };
      // P1 alone is (1 - F_d) / pi, less than Lambert; the specular lobes are bounded by D Vis.
      out.push_back(wrap(std::string(brdf::mr_lobe_name(l)) + "(r=" + rs + ")",
                         Lobe{brdf::MrLobeBrdf(l, r)}, l != brdf::MrLobe::kDiffuse, true,
                         ggx_radius));
    }
    for (double m : {0.0, 0.5, 1.0}) {
      struct Colored {
        brdf::UniformMrLobes u;
        double eval(const glm::dvec3& wo, const glm::dvec3& wi) const {
          return u.eval_colored(wo, wi);
        }
        brdf::Sample sample(const glm::dvec3& wo, double ul, const glm::dvec2& v) const {
          return u.sample_colored(wo, ul, v);
        }
        double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
          return u.pdf_colored(wo, wi);
        }
      };
      struct White {
        brdf::UniformMrLobes u;
        double eval(const glm::dvec3& wo, const glm::dvec3& wi) const {
          return u.eval_white(wo, wi);
        }
        brdf::Sample sample(const glm::dvec3& wo, double, const glm::dvec2& v) const {
          return u.sample_white(wo, v);
        }
        double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const { return u.pdf_white(wo, wi); }
      };
      const std::string ms = fmt(m);
      out.push_back(wrap("uniform-colored(m=" + ms + ",r=" + rs + ")",
                         Colored{brdf::UniformMrLobes(m, r)}, m > 0.0, true, ggx_radius));
      out.push_back(wrap("uniform-white(m=" + ms + ",r=" + rs + ")",
                         White{brdf::UniformMrLobes(m, r)}, true, true, ggx_radius));
    }
    // Phong at an exponent of comparable width: n ~ 2 / alpha^2 - 2, capped for rough cases.
    const double a = brdf::alpha_from_roughness(r);
    const double n = std::max(1.0, 2.0 / (a * a) - 2.0);
    // cos^n(x) ~ exp(-n x^2 / 2): 6 / sqrt(n) holds all but e^-18 of the lobe.
    const double phong_radius = 6.0 / std::sqrt(n);
    out.push_back(wrap("phong(kd=0.5,ks=0.5,n=" + fmt(n) + ")",
                       brdf::Phong(glm::dvec3(0.5), glm::dvec3(0.5), n), true, true, phong_radius));
    out.push_back(wrap("phong(kd=0,ks=1,n=" + fmt(n) + ")",
                       brdf::Phong(glm::dvec3(0.0), glm::dvec3(1.0), n), true, true, phong_radius));
  }
  return out;
}

}  // namespace trillium::testing
