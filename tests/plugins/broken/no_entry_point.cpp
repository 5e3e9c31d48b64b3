// contact.test_no_entry_point: a shared library without the tribosim_plugin_info entry point
// (a helper library dropped into a plugin folder); the loader must say it is no plugin.
extern "C" int tribosim_not_an_entry_point() {
    return 1;
}
