// A shared library without the contact-model entry points: the host must refuse it.
extern "C" int hertzmorph_not_a_plugin() { return 42; }
