#pragma once
// The plugin base classes and the context through which a node reads and writes scene state.
//
// Naming of shared quantities (fields on the surface grid unless noted; SI units):
//   height.<body>         m   surface profile of a body, positive towards the counter body
//   wear_depth.<body>     m   accumulated removed depth (lowers the height)
//   adhesive_wear_depth.<body> m accumulated depth removed by severe adhesive wear (lowers the
//                         height like wear_depth; a separate field so that mild and severe wear
//                         can each have one producer)
//   plastic_displacement  m   permanent (hardness-cap / plastic) surface depression, both bodies
//   pressure              Pa  contact pressure
//   shear_traction        Pa  tangential traction along x (q = mu p)
//   normal_displacement   m   combined elastic normal surface displacement
//   gap                   m   separation of the deformed surfaces (0 in contact)
//   contact_mask          1   1 where in contact, 0 elsewhere
//   friction_coefficient  1   local friction coefficient
//   heat_flux             W/m^2 frictional heat generated
//   temperature.<body>    K   surface temperature of a body
//   partition_factor      1   fraction of the heat going into body 1
// Volume fields (depth layers): stress.xx ... stress.yz, von_mises (Pa),
//   equivalent_plastic_strain (1), plastic_strain.xx ... (1).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tribosim/grid.hpp"
#include "tribosim/params.hpp"
#include "tribosim/scene.hpp"

namespace tribosim {

class Plugin {
public:
    virtual ~Plugin();
    // Called once after the kernel validated `params` against the plugin's schema.
    // Throws ParameterError for values that are valid alone but not together.
    virtual void configure(const Params& params, const Scene& scene) = 0;
};

// What a process node reads and writes: the edges of the workflow graph. An aggregate, written
// with designated initialisers: `return {.reads = {"pressure"}, .accumulates = {depth_}};`
struct NodeIo {
    std::vector<std::string> reads = {};           // needed in the same pass; a producer must exist
    std::vector<std::string> optional_reads = {};  // used when some node produces them
    // Value at the start of the current increment (no edge): what the previous increment left,
    // also when a coupled group runs this node again; the same inside and outside a group.
    std::vector<std::string> lagged_reads = {};
    std::vector<std::string> writes = {};  // one producer per quantity
    std::vector<std::string> adds = {};    // additive contributions: zeroed, then every adder adds
    // Cumulative quantities (wear depth, permanent depression): output(name) holds the value
    // before this node's contribution of the current increment; the node adds its increment
    // to it. The kernel keeps the value at the start of each coupled-group pass and restores
    // it whenever the group runs the node again, so every increment counts once; it is never
    // zeroed between increments. One or more accumulators per quantity, none of which writes
    // or adds it. Readers in the same pass see the current value, lagged readers the value at
    // the start of the increment.
    std::vector<std::string> accumulates = {};
};
enum class Phase {
    setup,      // runs once before the first increment (geometry, generated surfaces)
    increment,  // runs in every increment / coupling iteration
};

// Implemented by the kernel; valid only during ProcessNode::run / skip_reason.
class NodeContext {
public:
    virtual ~NodeContext();
    virtual const Scene& scene() const = 0;

    virtual bool has_field(const std::string& name) const = 0;
    virtual const Field& field(const std::string& name) const = 0;  // throws if absent
    // A field this node declared in writes/adds/accumulates; grid-shaped, zero on first use, kept
    // between increments (so a solver can warm start from its previous result). A field in
    // lagged_reads reads (field, has_field) as it was at the start of the increment.
    virtual Field& output(const std::string& name) = 0;

    virtual bool has_volume(const std::string& name) const = 0;
    virtual const VolumeField& volume(const std::string& name) const = 0;
    virtual VolumeField& volume_output(const std::string& name) = 0;

    // Loop program state.
    virtual double load() const = 0;               // N, normal load of this increment
    virtual double sliding_increment() const = 0;  // m, sliding distance in this increment
    virtual double sliding_distance() const = 0;   // m, accumulated at the end of this increment
    virtual double time() const = 0;               // s, at the end of this increment
    virtual double time_step() const = 0;          // s
    virtual int increment() const = 0;             // 0-based; 0 for a single solve
    virtual int coupling_iteration() const = 0;    // 0-based within a coupled group

    // Managed old state (the value at the start of the current increment, committed once per
    // increment by the kernel; during the setup phase: the start of the run). For a field this
    // node declares in lagged_reads or accumulates; a field that did not exist yet reads as zero.
    virtual const Field& at_increment_start(const std::string& name) const = 0;
    // This node's own scalar at the start of the current increment (0 if it had none), for
    // cumulative scalars: set_scalar("wear_volume", scalar_at_increment_start("wear_volume") + dV).
    virtual double scalar_at_increment_start(const std::string& quantity) const = 0;

    // Recorded as "<node id>.<quantity>" in summary.json and series.csv.
    virtual void set_scalar(const std::string& quantity, double value) = 0;
    virtual void report_convergence(int iterations, double residual, bool converged) = 0;
    // Whether a declared output is needed by a requested output or a downstream node.
    virtual bool wanted(const std::string& quantity) const = 0;
    virtual void warn(const std::string& message) = 0;
    virtual void debug(const std::string& message) = 0;
};

class ProcessNode : public Plugin {
public:
    virtual NodeIo io() const = 0;
    virtual Phase phase() const { return Phase::increment; }
    // A reason if the node has nothing to do in the current state (no plasticity below
    // yield, no anvil effect below its threshold); the kernel then skips it and says why.
    virtual std::optional<std::string> skip_reason(const NodeContext& context) const;
    virtual void run(NodeContext& context) = 0;
};

// Service plugins answer queries of other nodes (a hardness profile, a growth law). They are
// referenced by a `node` parameter and never run on their own.
class ServicePlugin : public Plugin {};

}  // namespace tribosim
