// The registry index shared by all model families, and the origin of a registration (dladdr).
#include "sph/core/Registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>

namespace sph {

RegistryBase::RegistryBase(std::string family, std::string modelName)
    : family_(std::move(family)), modelName_(std::move(modelName))
{
    all().push_back(this);
}

std::vector<RegistryBase*>& RegistryBase::all()
{
    static std::vector<RegistryBase*> registries;
    return registries;
}

std::vector<std::string>& RegistryBase::diagnostics()
{
    static std::vector<std::string> messages;
    return messages;
}

RegistryBase* RegistryBase::find(const std::string& family)
{
    for (RegistryBase* r : all()) {
        if (r->family() == family || r->modelName() == family) return r;
    }
    return nullptr;
}

std::size_t RegistryBase::totalModels()
{
    std::size_t n = 0;
    for (const RegistryBase* r : all()) n += r->size();
    return n;
}

std::vector<ModelInfo> RegistryBase::models() const
{
    std::vector<ModelInfo> out;
    for (const auto& kv : info_) out.push_back(kv.second);
    return out;
}

std::vector<std::string> RegistryBase::keys() const
{
    std::vector<std::string> out;
    for (const auto& kv : info_) out.push_back(kv.first);
    return out;
}

std::string RegistryBase::validChoices(const std::string& misspelt) const
{
    std::string s = "valid:";
    for (const auto& kv : info_) {
        s += " " + kv.first;
        if (kv.second.origin != "libsph") s += " (" + kv.second.origin + ")";
    }
    if (info_.empty()) s += " (none registered)";
    return s + didYouMean(misspelt, keys());
}

std::string RegistryBase::originOf(const void* address)
{
    Dl_info info{};
    static int anchor = 0;
    Dl_info self{};
    if (dladdr(address, &info) == 0 || info.dli_fname == nullptr) return "<unknown>";
    if (dladdr(&anchor, &self) != 0 && self.dli_fbase == info.dli_fbase) return "libsph";
    std::error_code ec;
    const auto p = std::filesystem::weakly_canonical(info.dli_fname, ec);
    return ec ? std::string(info.dli_fname) : p.string();
}

bool RegistryBase::addInfo(const std::string& key, const std::string& summary,
                           const void* address) noexcept
{
    try {
        const std::string origin = originOf(address);
        const auto it = info_.find(key);
        if (it != info_.end()) {
            diagnostics().push_back("Duplicate " + modelName_ + " '" + key + "' from " + origin
                                    + ": already registered by " + it->second.origin);
            return false;
        }
        info_[key] = ModelInfo{key, summary, origin};
        return true;
    } catch (...) {
        return false;
    }
}

} // namespace sph
