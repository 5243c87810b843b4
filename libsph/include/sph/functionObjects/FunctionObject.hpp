#pragma once
// Function objects (OpenFOAM's term): measurements taken during a run, listed in
// system/controlDict `functions { <name> { type surgeFront; ... } }`, each writing
// postProcessing/<name>/<startTime>/<name>.dat (see DataFile). They are built once and called
// after every step; each decides from its `writeEvery` (steps, default 1) or `writeInterval`
// (seconds of simulated time: a row at the first step at or after each multiple) when to write.
// Models implement one template for all dimensions through FunctionObjectOf (as corrections do).
#include "sph/core/Dictionary.hpp"
#include "sph/core/Export.hpp"
#include "sph/core/Registry.hpp"
#include "sph/functionObjects/DataFile.hpp"
#include "sph/physics/FluidSystem.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sph {

// What a function object needs to know about the run that builds it.
struct FunctionObjectContext {
    std::filesystem::path caseRoot;
    std::string startTimeName = "0"; // the folder under postProcessing/<name>/
    Real startTime = 0.0;
    bool restart = false;            // continue existing files, dropping rows at or after startTime
    int dimension = 2;
};

class SPH_EXPORT FunctionObject {
public:
    using Registry = sph::Registry<FunctionObject, const std::string&, const Dictionary&,
                                   const FunctionObjectContext&>;
    static Registry& registry();
    // Builds every entry of a `functions { ... }` dictionary (each a sub-dictionary with `type`).
    static std::vector<std::unique_ptr<FunctionObject>> New(const Dictionary& functions,
                                                            const FunctionObjectContext& context);

    FunctionObject(const std::string& name, const Dictionary& dict, const FunctionObjectContext& context);
    virtual ~FunctionObject() = default;

    const std::string& name() const { return name_; }
    const FunctionObjectContext& context() const { return context_; }

    // The fields it reads, which a -parallel run gathers for it on the master (the fewer, the
    // cheaper): every field by default, so that a plugin's function object works unchanged; the
    // built-in ones read the particles' state (stateFields) and the extra fields they name.
    struct FieldsRead {
        bool every = true;
        std::vector<std::string> extra; // besides the state, when not every
    };
    virtual FieldsRead fieldsRead() const { return {}; }
    // position, id, velocity, mass, density, pressure, volume and h, of the fluid and walls.
    static const std::vector<std::string>& stateFields();
    // Whether execute() at this step and time would write (it does not count as a call).
    bool isDue(Index step, Real time) const
    {
        if (writeInterval_ > 0) return slotOf(time) > lastSlot_;
        return writeEvery_ <= 1 || step % writeEvery_ == 0;
    }

    // Called after every step (and once at the start); writes when the step is due.
    void execute(const FluidSystem<1>& s) { if (due(s.step, s.time)) write(s); }
    void execute(const FluidSystem<2>& s) { if (due(s.step, s.time)) write(s); }
    void execute(const FluidSystem<3>& s) { if (due(s.step, s.time)) write(s); }

    virtual void write(const FluidSystem<1>& s) = 0;
    virtual void write(const FluidSystem<2>& s) = 0;
    virtual void write(const FluidSystem<3>& s) = 0;

    // Puts every row written so far into the file. The solvers call it at every output time, so
    // that a restart from any time directory finds all the rows before it (between outputs the
    // file is flushed about once a second, see DataFile::write).
    void flush()
    {
        if (file_) file_->flush();
    }

protected:
    std::optional<DataFile> file_; // the model's rows, if it writes any

private:
    // The multiple of the interval a time has reached (a relative 1e-9 tolerance, so a step
    // that lands on a multiple up to round-off counts).
    Index slotOf(Real time) const { return Index(std::floor(time / writeInterval_ * (1.0 + 1e-9) + 1e-9)); }
    bool due(Index step, Real time)
    {
        if (!isDue(step, time)) return false;
        if (writeInterval_ > 0) lastSlot_ = slotOf(time);
        return true;
    }
    std::string name_;
    FunctionObjectContext context_;
    Index writeEvery_;
    Real writeInterval_ = 0.0; // 0: by steps
    Index lastSlot_ = -1;
};

template <class Model>
class FunctionObjectOf : public FunctionObject {
public:
    using FunctionObject::FunctionObject;
    // The built-in models read the state alone unless they say otherwise.
    FieldsRead fieldsRead() const override { return {false, {}}; }
    void write(const FluidSystem<1>& s) override { static_cast<Model&>(*this).template writeRow<1>(s); }
    void write(const FluidSystem<2>& s) override { static_cast<Model&>(*this).template writeRow<2>(s); }
    void write(const FluidSystem<3>& s) override { static_cast<Model&>(*this).template writeRow<3>(s); }
};

} // namespace sph
