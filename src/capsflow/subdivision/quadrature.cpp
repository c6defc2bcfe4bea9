#include "capsflow/subdivision/quadrature.hpp"

namespace capsflow::subdivision {

std::vector<QuadraturePoint> quadrature_rule(Quadrature q) {
  switch (q) {
    case Quadrature::barycentre:
      return {{1.0 / 3.0, 1.0 / 3.0, 0.5}};
    case Quadrature::three_point:
      return {{1.0 / 6.0, 1.0 / 6.0, 1.0 / 6.0}, {2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0}, {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0}};
    case Quadrature::six_point: {
      // Dunavant (1985), degree 4.
      const double a = 0.445948490915965, wa = 0.223381589678011 / 2;
      const double b = 0.091576213509771, wb = 0.109951743655322 / 2;
      return {{a, a, wa}, {1 - 2 * a, a, wa}, {a, 1 - 2 * a, wa},
              {b, b, wb}, {1 - 2 * b, b, wb}, {b, 1 - 2 * b, wb}};
    }
  }
  return {};
}

}  // namespace capsflow::subdivision
