// contact.test_wrong_interface: declares the kind 'contact' but its factory makes a friction
// model; the kernel must refuse the instance before configuring it.
#include "broken_info.hpp"

namespace {
class NotAContact final : public tribosim::FrictionLaw {
public:
    tribosim::NodeIo io() const override { return {.writes = {"friction_coefficient"}}; }
    void configure(const tribosim::Params&, const tribosim::Scene&) override {}
    void run(tribosim::NodeContext&) override {}
};

std::unique_ptr<tribosim::Plugin> make_friction() {
    return std::make_unique<NotAContact>();
}

const tribosim::PluginInfo* wrong_interface_info() {
    static const tribosim::PluginInfo info{
        tribosim::kAbiVersion,    sizeof(tribosim::PluginInfo), "contact",     "contact.test_wrong_interface", "1.0.0",
        "wrong interface (test)", &broken::no_schema,           &make_friction};
    return &info;
}
}  // namespace

BOOST_DLL_ALIAS(wrong_interface_info, tribosim_plugin_info)
