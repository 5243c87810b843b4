// Test plugin that registers nothing: loading it must be an error, not a silent no-op.
namespace {
int unused = 0;
}
int sphEmptyPluginMarker() { return unused; }
