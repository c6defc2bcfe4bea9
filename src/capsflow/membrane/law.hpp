#pragma once
// The registry of in-plane laws: adding one is a new header and one entry here.
#include <variant>

#include "capsflow/membrane/neo_hookean.hpp"
#include "capsflow/membrane/skalak.hpp"

namespace capsflow::membrane {

using InPlaneLaw = std::variant<NeoHookean, Skalak>;

// W, dW/dI1, dW/dI2 of whichever law.
struct LawValues {
  double W, W1, W2;
};
inline LawValues evaluate(const InPlaneLaw& law, double I1, double I2) {
  return std::visit([&](const auto& l) { return LawValues{l.energy(I1, I2), l.dI1(I1, I2), l.dI2(I1, I2)}; }, law);
}

}  // namespace capsflow::membrane
