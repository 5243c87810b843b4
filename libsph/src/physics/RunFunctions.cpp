// The function objects of a flow run, on one process or many (see RunFunctions.hpp).
#include "RunFunctions.hpp"

#include <optional>
#include <set>
#include <string>

namespace sph {

template <int Dim>
RunFunctions<Dim>::RunFunctions(Case& c, FunctionObjectContext context, FluidSystem<Dim>& s,
                                DistributedSystem<Dim>* distributed, Real radius, const Communicator& comm)
    : s_(s), distributed_(distributed), comm_(comm)
{
    const Dictionary* fd = c.controlDict().findSubDict("functions");
    std::vector<std::unique_ptr<FunctionObject>> built;
    if (fd && comm.master()) built = FunctionObject::New(*fd, context);
    if (!distributed) {
        gathered_ = std::move(built); // one process: every model reads the whole system
        return;
    }
    // Which entries reduce: the master's models decide, every process builds those (quietly).
    std::vector<Real> flags(fd ? fd->keys().size() : 0, 0.0);
    for (std::size_t k = 0; k < built.size(); ++k) {
        flags[k] = built[k]->reduces() && built[k]->reach(s.dx) <= radius ? 1.0 : 0.0;
    }
    comm.max(flags);
    std::vector<bool> reduces(flags.size());
    for (std::size_t k = 0; k < flags.size(); ++k) reduces[k] = flags[k] > 0;
    if (comm.master()) {
        for (std::size_t k = 0; k < built.size(); ++k) {
            (reduces[k] ? reducing_ : gathered_).push_back(std::move(built[k]));
        }
    } else if (fd) {
        context.writes = false;
        reducing_ = FunctionObject::New(*fd, context, reduces);
    }
    for (const auto& fo : reducing_) readsNeighbours_ = readsNeighbours_ || fo->reach(s.dx) > 0;

    // The fields the gathered models read: the state and what they name (every field, sorted,
    // if one reads every field).
    std::set<std::string> fields(FunctionObject::stateFields().begin(), FunctionObject::stateFields().end());
    for (const auto& fo : gathered_) {
        const FunctionObject::FieldsRead r = fo->fieldsRead();
        readsEvery_ = readsEvery_ || r.every;
        fields.insert(r.extra.begin(), r.extra.end());
    }
    readsEvery_ = comm.max(Real(readsEvery_)) > 0;
    distributed->selectGatheredFields(std::vector<std::string>(fields.begin(), fields.end()));
}

template <int Dim>
void RunFunctions<Dim>::execute()
{
    if (!distributed_) {
        for (auto& fo : gathered_) fo->execute(s_);
        return;
    }
    executeReducing();
    executeGathered();
}

template <int Dim>
void RunFunctions<Dim>::executeReducing()
{
    // Every process holds the same models at the same step and time, so all of them find the same
    // ones due and take part in the same reductions.
    bool anyDue = false;
    for (const auto& fo : reducing_) anyDue = anyDue || fo->isDue(s_.step, s_.time);
    if (!anyDue) return;
    // The halo at the particles' current positions (the solver moves its own particles alone).
    if (readsNeighbours_) distributed_->fillFluid({{s_.fluid.position.data(), sizeof(Vec<Dim>)}});
    std::vector<FunctionObject*> due;
    std::vector<FunctionObject::Parts> parts;
    FunctionObject::Parts all;
    for (auto& fo : reducing_) {
        if (std::optional<FunctionObject::Parts> p = fo->partsIfDue(s_, distributed_->ownedFluid())) {
            due.push_back(fo.get());
            all.sums.insert(all.sums.end(), p->sums.begin(), p->sums.end());
            all.maxima.insert(all.maxima.end(), p->maxima.begin(), p->maxima.end());
            parts.push_back(std::move(*p));
        }
    }
    if (!all.sums.empty()) comm_.sum(all.sums);
    if (!all.maxima.empty()) comm_.max(all.maxima);
    if (!comm_.master()) return;
    std::size_t sum = 0, max = 0;
    for (std::size_t k = 0; k < due.size(); ++k) {
        FunctionObject::Parts& p = parts[k]; // the totals, in place of this process's parts
        for (Real& v : p.sums) v = all.sums[sum++];
        for (Real& v : p.maxima) v = all.maxima[max++];
        due[k]->writeTotals(s_, p);
    }
}

template <int Dim>
void RunFunctions<Dim>::executeGathered()
{
    bool due = false;
    for (const auto& fo : gathered_) due = due || fo->isDue(s_.step, s_.time);
    if (comm_.max(Real(due)) == 0) return;
    all_ = readsEvery_ ? distributed_->gathered() : distributed_->gatheredSelected();
    for (auto& fo : gathered_) fo->execute(all_);
}

template <int Dim>
void RunFunctions<Dim>::flush()
{
    for (auto& fo : reducing_) fo->flush();
    for (auto& fo : gathered_) fo->flush();
}

template class RunFunctions<1>;
template class RunFunctions<2>;
template class RunFunctions<3>;

} // namespace sph
