// maxload-cli import-urdf: a URDF's robot as a scene file for editing (scene/UrdfScene.h,
// docs/urdf.md).

#include "cli_batch.h"

#include "report/Export.h"
#include "scene/UrdfScene.h"

#include <iostream>

namespace maxload::cli {

int importUrdfCommand(const ImportArgs& args) {
    UrdfImportOptions o;
    o.baseLink = args.baseLink;
    o.toolLink = args.toolLink;
    if (args.toolPoint.size() == 3)
        o.toolPoint = Vec3(args.toolPoint[0], args.toolPoint[1], args.toolPoint[2]);
    for (const auto& [joint, value] : args.locks) o.locked[joint] = value;
    for (const auto& [joint, k] : args.motors) o.motors[joint] = {k.first, k.second};
    SceneDocument sd;
    try {
        std::optional<Json> templateDoc;
        if (!args.scene.empty()) templateDoc = readSceneFile(args.scene);
        sd = sceneFromUrdf(args.urdf, o, templateDoc ? &*templateDoc : nullptr, args.collision);
    } catch (const ScenarioError& e) {
        std::cerr << "maxload-cli: " << args.urdf << ": cannot be imported\n";
        for (const auto& is : e.issues()) std::cerr << "  error: " << is.text() << "\n";
        return kExitBadInput;
    }
    for (const auto& w : sd.warnings) std::cerr << "  note: " << w.text() << "\n";
    try {
        writeOutput(args.out, jsonFileText(sd.doc));
    } catch (const std::exception& e) {
        std::cerr << "maxload-cli: " << e.what() << "\n";
        return kExitBadInput;
    }
    std::cerr << "maxload-cli: wrote "
              << (args.out == "-" ? "the scene to standard output" : args.out) << " ("
              << sd.doc["joints"].size() << " joints, tool on '"
              << sd.doc["tool"]["joint"].get<std::string>() << "')\n";
    return kExitOk;
}

} // namespace maxload::cli
