/* fake_libsetae.c: a stand-in for a libsetae.so.1 (another soname major version) that has the
 * symbols the Python binding looks for, so that tests/python/test_setae.py can check the
 * binding's ImportError for a library of another version. Never linked into anything. */
const char *setae_version(void);
int setae_version_number(void);
void setae_scene_load_mem(void);
void setae_scene_clone(void);
void setae_summary_json(void);
void setae_discrete_summary_json(void);
void setae_scene_set_param(void);

const char *setae_version(void) { return "1.0.0"; }
int setae_version_number(void) { return 10000; }
void setae_scene_load_mem(void) {}
void setae_scene_clone(void) {}
void setae_summary_json(void) {}
void setae_discrete_summary_json(void) {}
void setae_scene_set_param(void) {}
