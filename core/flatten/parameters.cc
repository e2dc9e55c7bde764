// core/flatten/parameters.cc: dependency-ordered evaluation of parameter bindings (iterative
// depth-first, so long chains never overflow the stack) and range checks.
#include "core/flatten/parameters.h"

#include <charconv>
#include <cmath>
#include <cstdint>

namespace netdae::flatten {

namespace {

// Shortest text that reads back as `v`: "-1", "0.1", "1e-07".
std::string Number(double v) {
  if (std::isnan(v)) return "nan";  // to_chars would print the sign bit ("-nan")
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// The distinct parameters that `binding` reads, in first-seen order.
void CollectParameters(const sym::Expr& binding, std::vector<int>& out, std::vector<const sym::Node*>& stack,
                       std::vector<const sym::Node*>& seen) {
  out.clear();
  if (binding.IsBare()) return;
  stack.assign(1, binding.node());
  seen.clear();
  while (!stack.empty()) {
    const sym::Node* n = stack.back();
    stack.pop_back();
    // Bindings are a handful of nodes: a linear scan beats hashing.
    bool visited = false;
    for (const sym::Node* s : seen) visited = visited || s == n;
    if (visited) continue;
    seen.push_back(n);
    if (n->op == sym::Op::kParam) {
      out.push_back(n->index);
      continue;
    }
    for (int i = 0; i < n->nargs; ++i) stack.push_back(n->args[i]);
  }
}

[[noreturn]] void ThrowNonFinite(const FlatSystem& flat, int i, double v) {
  throw Error(DescribeParameter(flat, i) + " evaluates to " + Number(v) + ", not a finite number",
              flat.parameters[i].where);
}

}  // namespace

std::string DescribeParameter(const FlatSystem& flat, int index) {
  const FlatParameter& p = flat.parameters[index];
  if (p.component.empty()) return "parameter '" + p.name + "'";
  const std::string local =
      p.name.size() > p.component.size() && p.name.compare(0, p.component.size(), p.component) == 0
          ? p.name.substr(p.component.size() + 1)
          : p.name;
  // The flat system keeps a component's type only in its equations' origins (error path only).
  std::string type;
  for (const FlatEquation& e : flat.equations) {
    if (e.origin.component == p.component && !e.origin.type.empty()) {
      type = e.origin.type;
      break;
    }
  }
  return "parameter '" + local + "' of '" + p.component + "'" + (type.empty() ? "" : " (" + type + ")");
}

std::vector<double> EvaluateParameters(const FlatSystem& flat) {
  const int n = static_cast<int>(flat.parameters.size());
  std::vector<double> values(n, 0.0);
  enum : uint8_t { kNew, kOnStack, kDone };
  std::vector<uint8_t> state(n, kNew);
  for (int i = 0; i < n; ++i) {
    const sym::Expr& b = flat.parameters[i].binding;
    if (!b.IsConstant()) continue;
    values[i] = b.ConstantValue();
    if (!std::isfinite(values[i])) ThrowNonFinite(flat, i, values[i]);
    state[i] = kDone;
  }

  sym::EvalEnv env;
  env.leaf = [&values](const sym::Node* node) {
    return node->op == sym::Op::kParam ? values[node->index] : std::nan("");
  };
  struct Frame {
    int param;
    std::vector<int> deps;
    size_t next = 0;
  };
  std::vector<Frame> frames;
  std::vector<const sym::Node*> scratch_stack, scratch_seen;
  for (int root = 0; root < n; ++root) {
    if (state[root] != kNew) continue;
    frames.push_back({root, {}, 0});
    CollectParameters(flat.parameters[root].binding, frames.back().deps, scratch_stack, scratch_seen);
    state[root] = kOnStack;
    while (!frames.empty()) {
      Frame& f = frames.back();
      if (f.next < f.deps.size()) {
        const int d = f.deps[f.next++];
        if (state[d] == kDone) continue;
        if (state[d] == kOnStack) {
          // The cycle is the part of the stack from d's frame up to here.
          std::string names;
          size_t first = 0;
          while (frames[first].param != d) ++first;
          for (size_t k = first; k < frames.size(); ++k) names += flat.parameters[frames[k].param].name + " -> ";
          names += flat.parameters[d].name;
          throw Error("parameters depend on each other in a cycle: " + names, flat.parameters[d].where);
        }
        state[d] = kOnStack;
        frames.push_back({d, {}, 0});
        CollectParameters(flat.parameters[d].binding, frames.back().deps, scratch_stack, scratch_seen);
        continue;
      }
      const int p = f.param;
      values[p] = sym::Evaluate(flat.parameters[p].binding, env);
      if (!std::isfinite(values[p])) ThrowNonFinite(flat, p, values[p]);
      state[p] = kDone;
      frames.pop_back();
    }
  }
  return values;
}

void CheckParameterRanges(const FlatSystem& flat, const std::vector<double>& values) {
  NETDAE_CHECK(values.size() == flat.parameters.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const model::Range& r = flat.parameters[i].range;
    if (r.Contains(values[i])) continue;
    const std::string range = r.Describe();
    const bool interval = !range.empty() && (range[0] == '[' || range[0] == '(');
    throw Error(DescribeParameter(flat, static_cast<int>(i)) + " must be " + (interval ? "in " : "") + range +
                    ", got " + Number(values[i]),
                flat.parameters[i].where);
  }
}

}  // namespace netdae::flatten
