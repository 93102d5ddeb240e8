#pragma once
// ProbCog's test_smokers model (wts.smoking.mln, person = {Ann, Bob}, no evidence) grounded by
// hand: formula-level weights, the <=> formula one feature of two clauses.

#include "tests/engine/infer/test_networks.hpp"

namespace ksmc::engine::testing {

struct SmokersNetwork {
  GroundNetwork net;
  AtomId smokes[2], cancer[2], friends[2][2];
};

inline SmokersNetwork smokers_network() {
  SmokersNetwork s;
  auto atoms = add_atoms(s.net, 8);
  s.smokes[0] = atoms[0];
  s.smokes[1] = atoms[1];
  s.cancer[0] = atoms[2];
  s.cancer[1] = atoms[3];
  s.friends[0][0] = atoms[4];
  s.friends[0][1] = atoms[5];
  s.friends[1][0] = atoms[6];
  s.friends[1][1] = atoms[7];
  for (int x = 0; x < 2; ++x) soft(s.net, 1.126769, {{neg(s.smokes[x]), pos(s.cancer[x])}});
  for (int x = 0; x < 2; ++x) {
    for (int y = 0; y < 2; ++y) {
      AtomId f = s.friends[x][y], sx = s.smokes[x], sy = s.smokes[y];
      soft(s.net, 1.577776, {{neg(f), neg(sx), pos(sy)}, {neg(f), pos(sx), neg(sy)}});
    }
  }
  s.net.finalize();
  return s;
}

}  // namespace ksmc::engine::testing
