#pragma once
// Run-time selection. Each model family (kernels, corrections, ...) owns one Registry, created on
// first use inside a single exported function of libsph (one instance per process, no
// static-initialisation-order problems). A model registers with one line in its .cpp, the same
// line in a plugin:
//
//   const sph::Register<sph::Kernel, sph::CubicSpline> reg{"cubicSpline", "Monaghan M4 spline"};
//
// Registration never throws (an exception escaping a library constructor during dlopen aborts the
// process): a duplicate key goes to a diagnostics list that the plugin loader turns into an error.
#include "sph/core/Dictionary.hpp"
#include "sph/core/Export.hpp"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace sph {

struct ModelInfo {
    std::string key;
    std::string summary;
    std::string origin; // "libsph" or the path of the library or program that registered it
};

// Type-erased part shared by all registries: the index of families for -list and sphInfo.
class SPH_EXPORT RegistryBase {
public:
    RegistryBase(std::string family, std::string modelName);
    virtual ~RegistryBase() = default;
    RegistryBase(const RegistryBase&) = delete;
    RegistryBase& operator=(const RegistryBase&) = delete;

    const std::string& family() const { return family_; }       // "kernels"
    const std::string& modelName() const { return modelName_; } // "kernel"
    std::vector<ModelInfo> models() const;
    std::vector<std::string> keys() const;
    bool contains(const std::string& key) const { return info_.count(key) != 0; }
    std::size_t size() const { return info_.size(); }

    // "valid: cubicSpline (libsph), gaussian (libsph), ...; did you mean 'cubicSpline'?"
    std::string validChoices(const std::string& misspelt) const;

    static std::vector<RegistryBase*>& all();           // every family, sorted by name when listed
    static RegistryBase* find(const std::string& family); // by "kernels" or "kernel"
    static std::vector<std::string>& diagnostics();     // duplicate keys etc. since start
    static std::size_t totalModels();

    // Origin of code at `address`: "libsph" for libsph itself, else the file that holds it.
    static std::string originOf(const void* address);

protected:
    bool addInfo(const std::string& key, const std::string& summary, const void* address) noexcept;

private:
    std::string family_;
    std::string modelName_;
    std::map<std::string, ModelInfo> info_;
};

template <class Base, class... Args>
class Registry : public RegistryBase {
public:
    using Creator = std::unique_ptr<Base> (*)(Args...);
    using RegistryBase::RegistryBase;

    template <class Model>
    static std::unique_ptr<Base> creator(Args... args)
    {
        return std::make_unique<Model>(std::forward<Args>(args)...);
    }

    void add(const std::string& key, Creator create, const std::string& summary) noexcept
    {
        if (addInfo(key, summary, reinterpret_cast<const void*>(create))) {
            try {
                creators_[key] = create;
            } catch (...) {
            }
        }
    }

    // Builds the model named `key`; `context` locates the name for the error message.
    std::unique_ptr<Base> create(const std::string& key, const Dictionary& context,
                                 const std::string& entryKey, Args... args) const
    {
        const auto it = creators_.find(key);
        if (it == creators_.end()) {
            context.error(entryKey, "Unknown " + modelName() + " '" + key + "'", validChoices(key));
        }
        return it->second(std::forward<Args>(args)...);
    }

    // Reads `type` from dict, builds the model, then rejects keys of dict the model never read.
    std::unique_ptr<Base> select(const Dictionary& dict, Args... args) const
    {
        const std::string type = dict.get<std::string>("type");
        auto model = create(type, dict, "type", std::forward<Args>(args)...);
        dict.checkUnknownKeys({"type"});
        return model;
    }

private:
    std::map<std::string, Creator> creators_;
};

// One line registers a model: a namespace-scope `const Register<Base, Model> reg{key, summary};`
template <class Base, class Model>
struct Register {
    Register(const char* key, const char* summary) noexcept
    {
        auto& r = Base::registry();
        using R = std::remove_reference_t<decltype(r)>;
        r.add(key, &R::template creator<Model>, summary);
    }
};

} // namespace sph
