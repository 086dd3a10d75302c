#include "ffconform/mesa_version.h"

#include <cctype>

namespace ffc {

std::string mesa_version_in(const std::string& gl_version) {
    // "Mesa " then a dotted number, and a suffix such as "-devel" or "-rc2" up to the next blank.
    for (std::size_t at = gl_version.find("Mesa "); at != std::string::npos; at = gl_version.find("Mesa ", at + 1)) {
        const std::size_t begin = at + 5;
        std::size_t end = begin;
        while (end < gl_version.size() && !std::isspace(static_cast<unsigned char>(gl_version[end]))) ++end;
        const std::string word = gl_version.substr(begin, end - begin);
        if (!word.empty() && std::isdigit(static_cast<unsigned char>(word[0])) && word.find('.') != std::string::npos)
            return word;
    }
    return "";
}

std::optional<MesaVersionCheck> check_mesa_version(const BackendSpec& ref, const BackendIdentity& ref_identity,
                                                   const BackendSpec& test, const BackendIdentity& test_identity) {
    std::optional<MesaVersionCheck> found;
    const std::pair<const BackendSpec*, const BackendIdentity*> sides[] = {{&ref, &ref_identity}, {&test, &test_identity}};
    for (auto [spec, identity] : sides) {
        if (spec->kind != BackendKind::mesa && spec->kind != BackendKind::osmesa) continue;
        const std::string loaded = mesa_version_in(identity->version);
        if (loaded.empty()) continue; // not a Mesa (another OSMesa-ABI library)
        MesaVersionCheck check;
        check.modelled = kModelledMesaVersion;
        check.loaded = loaded;
        check.matches = loaded == check.modelled;
        if (!found || (found->matches && !check.matches)) found = check;
    }
    return found;
}

std::string mesa_version_warning(const MesaVersionCheck& check, const std::string& side_name) {
    return "warning: " + side_name + " is Mesa " + check.loaded + "; the shim's profiles model Mesa " + check.modelled +
           ", so differences may come from the Mesa version rather than the shim (docs/mesa-facts.md)";
}

} // namespace ffc
