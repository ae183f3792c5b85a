#include "pipeline/slices/lobe_model.h"

namespace trillium::pipeline {

LobeModel LobeModel::lambert() {
  return LobeModel("lambert", 0.0, 0.0, brdf::Lambert{glm::dvec3(1.0)});
}

LobeModel LobeModel::mr_uniform(bool colored, double metallic, double roughness) {
  brdf::UniformMrLobes lobes(metallic, roughness);
  if (colored) return LobeModel("mr-uniform-colored", roughness, metallic, UniformColored{lobes});
  return LobeModel("mr-uniform-white", roughness, metallic, UniformWhite{lobes});
}

LobeModel LobeModel::mr_term(brdf::MrLobe lobe, double roughness) {
  return LobeModel(std::string(brdf::mr_lobe_name(lobe)), roughness, 0.0,
                   brdf::MrLobeBrdf(lobe, roughness));
}

LobeModel LobeModel::phong_specular(double exponent) {
  return LobeModel("phong-specular", exponent, 0.0,
                   brdf::Phong(glm::dvec3(0.0), glm::dvec3(1.0), exponent));
}

bool LobeModel::has_ggx_term() const {
  if (std::holds_alternative<UniformColored>(impl_)) return metallic_ > 0.0;
  if (std::holds_alternative<UniformWhite>(impl_)) return true;
  return kind_.starts_with("mr-") && kind_ != "mr-diffuse";
}

double LobeModel::eval(const glm::dvec3& wo, const glm::dvec3& wi) const {
  struct V {
    const glm::dvec3 &wo, &wi;
    double operator()(const brdf::Lambert& l) const { return l.eval(wo, wi).x; }
    double operator()(const UniformColored& u) const { return u.lobes.eval_colored(wo, wi); }
    double operator()(const UniformWhite& u) const { return u.lobes.eval_white(wo, wi); }
    double operator()(const brdf::MrLobeBrdf& m) const { return m.eval(wo, wi); }
    double operator()(const brdf::Phong& p) const { return p.eval(wo, wi).x; }
  };
  return std::visit(V{wo, wi}, impl_);
}

brdf::Sample LobeModel::sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const {
  struct V {
    const glm::dvec3& wo;
    double ul;
    const glm::dvec2& u;
    brdf::Sample operator()(const brdf::Lambert& l) const { return l.sample(wo, ul, u); }
    brdf::Sample operator()(const UniformColored& c) const {
      return c.lobes.sample_colored(wo, ul, u);
    }
    brdf::Sample operator()(const UniformWhite& w) const { return w.lobes.sample_white(wo, u); }
    brdf::Sample operator()(const brdf::MrLobeBrdf& m) const { return m.sample(wo, u); }
    brdf::Sample operator()(const brdf::Phong& p) const { return p.sample(wo, ul, u); }
  };
  return std::visit(V{wo, u_lobe, u}, impl_);
}

double LobeModel::pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
  struct V {
    const glm::dvec3 &wo, &wi;
    double operator()(const brdf::Lambert& l) const { return l.pdf(wo, wi); }
    double operator()(const UniformColored& c) const { return c.lobes.pdf_colored(wo, wi); }
    double operator()(const UniformWhite& w) const { return w.lobes.pdf_white(wo, wi); }
    double operator()(const brdf::MrLobeBrdf& m) const { return m.pdf(wo, wi); }
    double operator()(const brdf::Phong& p) const { return p.pdf(wo, wi); }
  };
  return std::visit(V{wo, wi}, impl_);
}

}  // namespace trillium::pipeline
