// Labanseg.Build.cs — Unreal Engine external (third-party) module wrapping liblabanseg.
// NOT BUILT HERE (no Unreal Engine in this repository's CI). Layout in a project or plugin:
//   Source/ThirdParty/Labanseg/Labanseg.Build.cs     this file
//   Source/ThirdParty/Labanseg/include/labanseg/labanseg.h
//   Source/ThirdParty/Labanseg/lib/Linux/liblabanseg.so.2   (cmake --install output)
//   Source/ThirdParty/Labanseg/lib/Win64/labanseg.dll + labanseg.lib
// A game module lists "Labanseg" in PublicDependencyModuleNames (see LabansegComponent.*).
using System.IO;
using UnrealBuildTool;

public class Labanseg : ModuleRules
{
    public Labanseg(ReadOnlyTargetRules Target) : base(Target)
    {
        Type = ModuleType.External;
        PublicSystemIncludePaths.Add(Path.Combine(ModuleDirectory, "include"));
        string LibDir = Path.Combine(ModuleDirectory, "lib", Target.Platform.ToString());
        if (Target.Platform == UnrealTargetPlatform.Win64)
        {
            PublicAdditionalLibraries.Add(Path.Combine(LibDir, "labanseg.lib"));
            PublicDelayLoadDLLs.Add("labanseg.dll");
            RuntimeDependencies.Add("$(BinaryOutputDir)/labanseg.dll", Path.Combine(LibDir, "labanseg.dll"));
        }
        else if (Target.Platform == UnrealTargetPlatform.Linux)
        {
            PublicAdditionalLibraries.Add(Path.Combine(LibDir, "liblabanseg.so.2"));
            RuntimeDependencies.Add("$(BinaryOutputDir)/liblabanseg.so.2", Path.Combine(LibDir, "liblabanseg.so.2"));
        }
        // The model file ships as a non-UFS file next to the game's content.
        RuntimeDependencies.Add("$(ProjectDir)/Content/Labanseg/effort.lsm", StagedFileType.NonUFS);
    }
}
