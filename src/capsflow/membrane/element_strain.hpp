#pragma once
// In-plane strain of each element of a deformed limit surface, for pictures
// and diagnostics: the principal stretches lambda1 >= lambda2 (square roots of
// the eigenvalues of Gbar^{-1} g, with g and Gbar the current and reference
// metrics a_a . a_b at a quadrature point), the area dilation
// J = lambda1 lambda2 = sqrt(det g / det Gbar), and the principal Cauchy
// tensions T1, T2 of the in-plane law at those stretches (tensions.hpp, units
// G_s of the law). Each value is the quadrature-weighted mean over the
// element's points.
#include <vector>

#include "capsflow/membrane/law.hpp"
#include "capsflow/subdivision/limit_evaluation.hpp"
#include "capsflow/subdivision/stencils.hpp"

namespace capsflow::membrane {

struct ElementStrain {
  std::vector<double> lambda1, lambda2, area_dilation, T1, T2;  // one per element
};

// `law` null: stretches and dilation only (T1, T2 left empty), e.g. for the thin shell.
ElementStrain element_strains(const subdivision::SurfaceStencils& stencils,
                              const std::vector<subdivision::SurfaceJet>& reference,
                              const std::vector<subdivision::SurfaceJet>& current, const InPlaneLaw* law);

}  // namespace capsflow::membrane
