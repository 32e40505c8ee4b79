#include "adam/robot_spec.hpp"

#include <algorithm>
#include <stdexcept>

namespace adam {

RobotSpec RobotSpec::from_modules(std::vector<Module> modules,
                                  std::array<double, 3> head_orientation_deg) {
  const int n = static_cast<int>(modules.size());
  RobotSpec robot;
  robot.m_head_orientation_deg = head_orientation_deg;
  if (n == 0) return robot;
  if (modules[0].parent != -1)
    throw std::invalid_argument("RobotSpec: expected modules[0] to be the head (parent -1), got parent " +
                                std::to_string(modules[0].parent));

  // Children lists, checked for faces used twice.
  std::vector<std::vector<int>> kids(n);
  for (int i = 1; i < n; ++i) {
    const Module& m = modules[i];
    if (m.parent < 0 || m.parent >= n || m.parent == i)
      throw std::invalid_argument("RobotSpec: module '" + m.name + "' has parent index " +
                                  std::to_string(m.parent) + ", expected 0.." + std::to_string(n - 1));
    if (m.at < 0 || m.at >= kFaceCount || m.with < 0 || m.with >= kFaceCount)
      throw std::invalid_argument("RobotSpec: module '" + m.name + "' has faces at=" + std::to_string(m.at) +
                                  " with=" + std::to_string(m.with) + ", expected 0..9");
    kids[m.parent].push_back(i);
  }
  for (int i = 0; i < n; ++i) {
    auto& k = kids[i];
    std::sort(k.begin(), k.end(), [&](int a, int b) { return modules[a].at < modules[b].at; });
    for (std::size_t j = 0; j < k.size(); ++j) {
      const Face f = modules[k[j]].at;
      if ((j > 0 && modules[k[j - 1]].at == f) || (i != 0 && modules[i].with == f))
        throw std::invalid_argument("RobotSpec: face P" + std::to_string(f) + " of module '" + modules[i].name +
                                    "' carries two modules");
    }
  }

  // Iterative preorder; children pushed in reverse so the lowest face comes first.
  std::vector<int> order;
  order.reserve(n);
  std::vector<int> new_index(n, -1);
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    if (new_index[i] != -1) throw std::invalid_argument("RobotSpec: the parents contain a cycle");
    new_index[i] = static_cast<int>(order.size());
    order.push_back(i);
    for (auto it = kids[i].rbegin(); it != kids[i].rend(); ++it) stack.push_back(*it);
  }
  if (static_cast<int>(order.size()) != n)
    throw std::invalid_argument("RobotSpec: " + std::to_string(n - static_cast<int>(order.size())) +
                                " modules are not connected to the head");

  robot.m_modules.reserve(n);
  for (int old : order) {
    Module m = std::move(modules[old]);
    m.parent = m.parent < 0 ? -1 : new_index[m.parent];
    m.subtree_size = 1;
    if (m.parent < 0) {  // the head is attached to nothing: its attachment is canonical
      m.at = kDefaultAtFace;
      m.with = kDefaultWithFace;
      m.orient = Orientation::N;
    }
    robot.m_modules.push_back(std::move(m));
  }
  // Subtree sizes: in preorder every child comes after its parent, so a reverse sweep works.
  for (int i = n - 1; i > 0; --i) robot.m_modules[robot.m_modules[i].parent].subtree_size += robot.m_modules[i].subtree_size;
  robot.rebuild_lookup();
  if (robot.m_lookup.size() != robot.m_modules.size()) {
    std::unordered_map<std::string, int> seen;
    for (const Module& m : robot.m_modules)
      if (!seen.emplace(m.name, 0).second) throw std::invalid_argument("RobotSpec: module name '" + m.name + "' repeats");
  }
  return robot;
}

void RobotSpec::rebuild_lookup() {
  m_lookup.clear();
  m_lookup.reserve(m_modules.size());
  for (std::size_t i = 0; i < m_modules.size(); ++i) m_lookup.emplace(m_modules[i].name, static_cast<int>(i));
}

int RobotSpec::find(const std::string& name) const {
  auto it = m_lookup.find(name);
  return it == m_lookup.end() ? -1 : it->second;
}

std::vector<int> RobotSpec::children(int i) const {
  std::vector<int> out;
  const int end = i + m_modules[i].subtree_size;
  for (int c = i + 1; c < end; c += m_modules[c].subtree_size) out.push_back(c);
  return out;
}

int RobotSpec::child_at(int i, Face f) const {
  const int end = i + m_modules[i].subtree_size;
  for (int c = i + 1; c < end; c += m_modules[c].subtree_size)
    if (m_modules[c].at == f) return c;
  return -1;
}

int RobotSpec::depth(int i) const {
  int d = 0;
  for (int p = m_modules[i].parent; p >= 0; p = m_modules[p].parent) ++d;
  return d;
}

int RobotSpec::tree_depth() const {
  std::vector<int> d(m_modules.size(), 0);
  int best = 0;
  for (std::size_t i = 1; i < m_modules.size(); ++i) {
    d[i] = d[m_modules[i].parent] + 1;
    best = std::max(best, d[i]);
  }
  return best;
}

HingeKind hinge_kind(const HingeParams& p) {
  if (p.powered) return HingeKind::Powered;
  if (p.soft) return HingeKind::Elastic;
  return HingeKind::Rigid;
}

const char* hinge_kind_name(HingeKind kind) {
  switch (kind) {
    case HingeKind::Powered: return "powered";
    case HingeKind::Elastic: return "elastic";
    case HingeKind::Rigid: break;
  }
  return "rigid";
}

}  // namespace adam
