// Surface plugins that fail the way a careless plugin does, one fault each (FAULT selects): a
// `throw 42` (not a std::exception) from the constructor, configure() or run(), a segfault or an
// exit(0) in run(), a schema() that throws, a library whose static constructor segfaults, and a
// run() that sleeps (to interrupt a run that is under way). The kernel must turn each into a
// clean error naming the plugin and the phase; in a sweep only the faulty points fail. Faults of
// run() fire only where `height` >= `trigger`, so that a sweep over the height has good points
// and bad ones. Parameters as surface.test_constant plus `trigger` (and `sleep`).
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "tribosim/sdk.hpp"

#define FAULT_THROW_INT_CONSTRUCTOR 1
#define FAULT_THROW_INT_CONFIGURE 2
#define FAULT_THROW_INT_RUN 3
#define FAULT_SEGFAULT_RUN 4
#define FAULT_EXIT_RUN 5
#define FAULT_SCHEMA_THROWS 6
#define FAULT_STATIC_CONSTRUCTOR 7
#define FAULT_SLOW_RUN 8

namespace {

// A real invalid write, as a plugin bug would do (through a volatile pointer, so that the
// compiler cannot see that it is null and drop the write as undefined).
int* volatile nowhere = nullptr;
void segfault() {
    *nowhere = 1;
}

#if FAULT == FAULT_STATIC_CONSTRUCTOR
// Runs when the library is opened, before the loader can check anything.
struct CrashOnLoad {
    CrashOnLoad() { segfault(); }
} crash_on_load;
#endif

class FaultySurface final : public tribosim::SurfaceModel {
public:
    FaultySurface() {
        if (FAULT == FAULT_THROW_INT_CONSTRUCTOR) throw 42;
    }
    static tribosim::ParameterSchema schema() {
        if (FAULT == FAULT_SCHEMA_THROWS) throw std::runtime_error("schema() failing on purpose");
        return tribosim::ParameterSchema()
            .body("body", "body that gets the height")
            .number("height", "m", "height added everywhere", 0.0, {-1.0, 1.0})
            .number("trigger", "m", "the fault of run() fires where height >= trigger", 0.0, {-1.0, 1.0})
            .number("sleep", "s", "time run() waits (the slow plugin)", 0.0, {0.0, 600.0});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        if (FAULT == FAULT_THROW_INT_CONFIGURE) throw 42;
        body_ = params.string("body");
        height_ = params.number("height");
        trigger_ = params.number("trigger");
        sleep_ = params.number("sleep");
    }
    tribosim::NodeIo io() const override { return {.adds = {"height." + body_}}; }
    void run(tribosim::NodeContext& context) override {
        if (height_ >= trigger_) {
            if (FAULT == FAULT_THROW_INT_RUN) throw 42;
            if (FAULT == FAULT_SEGFAULT_RUN) segfault();
            if (FAULT == FAULT_EXIT_RUN) std::exit(0);
        }
        if (FAULT == FAULT_SLOW_RUN) std::this_thread::sleep_for(std::chrono::duration<double>(sleep_));
        context.output("height." + body_) += height_;
    }

private:
    std::string body_;
    double height_ = 0, trigger_ = 0, sleep_ = 0;
};

}  // namespace

#if FAULT == FAULT_THROW_INT_CONSTRUCTOR
TRIBOSIM_PLUGIN(FaultySurface, "test_throw_int_constructor", "1.0.0", "constructor throws an int (test)")
#elif FAULT == FAULT_THROW_INT_CONFIGURE
TRIBOSIM_PLUGIN(FaultySurface, "test_throw_int_configure", "1.0.0", "configure() throws an int (test)")
#elif FAULT == FAULT_THROW_INT_RUN
TRIBOSIM_PLUGIN(FaultySurface, "test_throw_int_run", "1.0.0", "run() throws an int (test)")
#elif FAULT == FAULT_SEGFAULT_RUN
TRIBOSIM_PLUGIN(FaultySurface, "test_segfault_run", "1.0.0", "run() segfaults (test)")
#elif FAULT == FAULT_EXIT_RUN
TRIBOSIM_PLUGIN(FaultySurface, "test_exit_run", "1.0.0", "run() calls exit(0) (test)")
#elif FAULT == FAULT_SCHEMA_THROWS
TRIBOSIM_PLUGIN(FaultySurface, "test_schema_throws", "1.0.0", "schema() throws (test)")
#elif FAULT == FAULT_STATIC_CONSTRUCTOR
TRIBOSIM_PLUGIN(FaultySurface, "test_crash_on_load", "1.0.0", "static constructor segfaults (test)")
#else
TRIBOSIM_PLUGIN(FaultySurface, "test_slow", "1.0.0", "run() sleeps (test)")
#endif
