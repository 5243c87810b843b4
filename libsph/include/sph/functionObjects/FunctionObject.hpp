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
    bool writes = true;              // false: another process writes the rows (-parallel runs)
};

class SPH_EXPORT FunctionObject {
public:
    using Registry = sph::Registry<FunctionObject, const std::string&, const Dictionary&,
                                   const FunctionObjectContext&>;
    static Registry& registry();
    // Builds every entry of a `functions { ... }` dictionary (each a sub-dictionary with `type`),
    // or those whose flag in `which` (one an entry, in order) is set.
    static std::vector<std::unique_ptr<FunctionObject>> New(const Dictionary& functions,
                                                            const FunctionObjectContext& context,
                                                            const std::vector<bool>& which = {});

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

    // A -parallel run's alternative to gathering the particles on the master, for a row made of
    // sums and maxima over the fluid particles (ReducingFunctionObjectOf; the built-in
    // surgeFront, columnHeight and energy): each process computes the parts of its own particles
    // (the first `owned` fluid particles of s; the rest are a halo holding every particle within
    // a kernel radius of them, at their current positions), the run adds the sums and takes the
    // maxima over the processes, and the master writes the row from the totals. A model that
    // reduces is built on every process (context.writes false but on the master) and opens its
    // file with openFile.
    struct Parts {
        std::vector<Real> sums;
        std::vector<Real> maxima;
    };
    virtual bool reduces() const { return false; }
    // How far from a particle its part reads the others (at most a kernel radius to reduce).
    virtual Real reach(Real /*dx*/) const { return 0.0; }
    // This process's parts when the step is due (and counts as the call), else nothing.
    template <int Dim>
    std::optional<Parts> partsIfDue(const FluidSystem<Dim>& s, std::size_t owned)
    {
        if (!due(s.step, s.time)) return std::nullopt;
        return parts(s, owned);
    }
    virtual Parts parts(const FluidSystem<1>& s, std::size_t owned) const;
    virtual Parts parts(const FluidSystem<2>& s, std::size_t owned) const;
    virtual Parts parts(const FluidSystem<3>& s, std::size_t owned) const;
    // The row from every process's parts combined (on the writing process).
    virtual void writeTotals(const FluidSystem<1>& s, const Parts& total);
    virtual void writeTotals(const FluidSystem<2>& s, const Parts& total);
    virtual void writeTotals(const FluidSystem<3>& s, const Parts& total);

    // Puts every row written so far into the file. The solvers call it at every output time, so
    // that a restart from any time directory finds all the rows before it (between outputs the
    // file is flushed about once a second, see DataFile::write).
    void flush()
    {
        if (file_) file_->flush();
    }

protected:
    std::optional<DataFile> file_; // the model's rows, if it writes any
    // Opens postProcessing/<name>/<startTime>/<name>.dat with these columns, unless another
    // process writes the rows.
    void openFile(const std::vector<std::string>& columns);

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

// A model whose row is reduced from parts (see FunctionObject::Parts). It implements
//   template <int Dim> Parts partsOf(const FluidSystem<Dim>& s, std::size_t owned) const;
//   template <int Dim> void totalsRow(const FluidSystem<Dim>& s, const Parts& total);
// A one-process run writes the row from the whole system's parts: the same path.
template <class Model>
class ReducingFunctionObjectOf : public FunctionObject {
public:
    using FunctionObject::FunctionObject;
    FieldsRead fieldsRead() const override { return {false, {}}; }
    bool reduces() const override { return true; }
    void write(const FluidSystem<1>& s) override { writeTotals(s, parts(s, s.fluid.size())); }
    void write(const FluidSystem<2>& s) override { writeTotals(s, parts(s, s.fluid.size())); }
    void write(const FluidSystem<3>& s) override { writeTotals(s, parts(s, s.fluid.size())); }
    Parts parts(const FluidSystem<1>& s, std::size_t owned) const override { return model().template partsOf<1>(s, owned); }
    Parts parts(const FluidSystem<2>& s, std::size_t owned) const override { return model().template partsOf<2>(s, owned); }
    Parts parts(const FluidSystem<3>& s, std::size_t owned) const override { return model().template partsOf<3>(s, owned); }
    void writeTotals(const FluidSystem<1>& s, const Parts& t) override { static_cast<Model&>(*this).template totalsRow<1>(s, t); }
    void writeTotals(const FluidSystem<2>& s, const Parts& t) override { static_cast<Model&>(*this).template totalsRow<2>(s, t); }
    void writeTotals(const FluidSystem<3>& s, const Parts& t) override { static_cast<Model&>(*this).template totalsRow<3>(s, t); }

private:
    const Model& model() const { return static_cast<const Model&>(*this); }
};

} // namespace sph
