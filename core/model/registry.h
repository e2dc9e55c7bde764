// core/model/registry.h: the component library as a value: type name -> factory and documentation.
// Filled by components/register_all.cc; no static registration.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/component.h"

namespace netdae::model {

struct ComponentType {
  std::string name;    // qualified: "rotational.Inertia"
  std::string family;  // "rotational"
  std::string doc;     // one-line documentation
  std::string equations;  // the equations in words/maths, for docs/components.md
  std::string source;  // where the equations come from
  std::function<std::unique_ptr<Component>(ComponentContext&)> factory;
};

class Registry {
 public:
  /// Registers type T, which has static kType, kDoc, kEquations, kSource and a constructor taking
  /// ComponentContext&.
  template <typename T>
  void Add() {
    ComponentType t;
    t.name = std::string(T::kType);
    t.family = t.name.substr(0, t.name.find('.'));
    t.doc = std::string(T::kDoc);
    t.equations = std::string(T::kEquations);
    t.source = std::string(T::kSource);
    t.factory = [](ComponentContext& ctx) -> std::unique_ptr<Component> { return std::make_unique<T>(ctx); };
    AddType(std::move(t));
  }
  void AddType(ComponentType t);

  const ComponentType* Find(std::string_view name) const;
  std::vector<std::string> Names() const;
  const std::map<std::string, ComponentType, std::less<>>& types() const { return types_; }

  /// Builds an instance; throws netdae::Error naming the closest type for an unknown name.
  std::unique_ptr<Component> Create(const std::string& type, ComponentContext& ctx) const;

 private:
  std::map<std::string, ComponentType, std::less<>> types_;
};

}  // namespace netdae::model
