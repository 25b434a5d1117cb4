#include "lines/edge_chain.h"

#include <sstream>

namespace siv {

double chain_length(const EdgeChain& chain) {
  double len = 0;
  for (std::size_t i = 1; i < chain.points.size(); ++i) len += (chain.points[i] - chain.points[i - 1]).norm();
  if (chain.closed && chain.points.size() > 2) len += (chain.points.front() - chain.points.back()).norm();
  return len;
}

std::string to_string(const EdgeChain& chain) {
  std::ostringstream out;
  out.precision(4);
  out << "chain of " << chain.points.size() << " points, " << chain_length(chain) << " px, "
      << (chain.closed ? "closed" : "open");
  return out.str();
}

}  // namespace siv
