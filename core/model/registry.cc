// core/model/registry.cc: type lookup with suggestions for misspelt names.
#include "core/model/registry.h"

namespace netdae::model {

void Registry::AddType(ComponentType t) {
  NETDAE_CHECK(!types_.count(t.name));
  const std::string name = t.name;
  types_.emplace(name, std::move(t));
}

const ComponentType* Registry::Find(std::string_view name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::Names() const {
  std::vector<std::string> out;
  out.reserve(types_.size());
  for (const auto& [name, t] : types_) out.push_back(name);
  return out;
}

std::unique_ptr<Component> Registry::Create(const std::string& type, ComponentContext& ctx) const {
  const ComponentType* t = Find(type);
  if (!t) {
    Location w = ctx.where();
    if (!w.pointer.empty()) w.pointer += "/type";
    throw Error("unknown component type '" + type + "'" + DidYouMean(type, Names()), w);
  }
  return t->factory(ctx);
}

}  // namespace netdae::model
