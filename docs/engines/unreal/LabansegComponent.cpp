// LabansegComponent.cpp — see LabansegComponent.h. NOT BUILT HERE.
#include "LabansegComponent.h"

#include "Components/SkeletalMeshComponent.h"

ULabansegComponent::ULabansegComponent() { PrimaryComponentTick.bCanEverTick = true; }

void ULabansegComponent::BeginPlay() {
  Super::BeginPlay();
  auto* SkelMesh = Cast<USkeletalMeshComponent>(Mesh.GetComponent(GetOwner()));
  if (!SkelMesh || labanseg_abi_version() != LABANSEG_ABI_VERSION) return;
  if (labanseg_model_load_file(TCHAR_TO_UTF8(*ModelFile.FilePath), &Model) != LABANSEG_OK) {
    UE_LOG(LogTemp, Error, TEXT("labanseg: %s"), UTF8_TO_TCHAR(labanseg_last_error_message()));
    return;
  }
  SkelMesh->GetBoneNames(Bones);
  TArray<FTCHARToUTF8> Utf8;
  TArray<const char*> Names;
  TArray<int32> Parents;
  for (const FName& Bone : Bones) Utf8.Emplace(*Bone.ToString());
  for (int32 i = 0; i < Bones.Num(); ++i) {
    Names.Add(Utf8[i].Get());
    Parents.Add(SkelMesh->GetBoneIndex(SkelMesh->GetParentBone(Bones[i])));
  }
  labanseg_skeleton_desc Desc{};
  Desc.struct_size = sizeof Desc;
  Desc.joint_count = Bones.Num();
  Desc.joint_names = Names.GetData();
  Desc.parents = Parents.GetData();
  Desc.native_fps = 60.0;  // the tick rate this component expects
  labanseg_stream_options Options;
  labanseg_stream_options_default(&Options);
  Options.limb_streams = 0;  // this component reports the body stream only: less work
  if (labanseg_skeleton_create(&Desc, &Skeleton) != LABANSEG_OK ||
      labanseg_stream_create(Model, Skeleton, &Options, &Stream) != LABANSEG_OK) {
    UE_LOG(LogTemp, Error, TEXT("labanseg: %s"), UTF8_TO_TCHAR(labanseg_last_error_message()));
  }
  Xyz.SetNumZeroed(Bones.Num() * 3);
}

void ULabansegComponent::TickComponent(float DeltaTime, ELevelTick TickType, FActorComponentTickFunction* Tick) {
  Super::TickComponent(DeltaTime, TickType, Tick);
  auto* SkelMesh = Cast<USkeletalMeshComponent>(Mesh.GetComponent(GetOwner()));
  if (!SkelMesh || Stream.id == 0) return;
  for (int32 i = 0; i < Bones.Num(); ++i) {
    // Unreal is Z up, centimetres: swap to Y up (units are free: the body scale normalises them).
    const FVector P = SkelMesh->GetBoneLocation(Bones[i], EBoneSpaces::WorldSpace);
    Xyz[3 * i + 0] = P.X;
    Xyz[3 * i + 1] = P.Z;
    Xyz[3 * i + 2] = P.Y;
  }
  labanseg_stream_push(Stream, Xyz.GetData(), Xyz.Num(), GetWorld()->GetTimeSeconds());
  labanseg_event Events[16];
  size_t Count = 0;
  while (labanseg_stream_poll(Stream, Events, 16, sizeof(labanseg_event), &Count) == LABANSEG_OK && Count > 0) {
    for (size_t k = 0; k < Count; ++k) {
      const labanseg_event& E = Events[k];
      if (E.stream != LABANSEG_STREAM_BODY) continue;
      FLabansegMotion M;
      M.MotionId = E.motion;
      M.StartSeconds = E.start_s;
      M.EndSeconds = E.end_s;
      M.Limb = UTF8_TO_TCHAR(labanseg_limb_name(E.limb));
      if (E.kind == LABANSEG_EVENT_STARTED) {
        OnMotionStarted.Broadcast(M);
      } else if (E.kind == LABANSEG_EVENT_CANCELLED) {
        OnMotionCancelled.Broadcast(M);
      } else {  // LABANSEG_EVENT_ENDED: final
        for (int f = 0; f < LABANSEG_EFFORT_FACTOR_COUNT; ++f) M.Elements.Add(E.element[f]);
        M.Confidence = E.confidence;
        M.LatencySeconds = E.latency_s;
        OnMotion.Broadcast(M);
      }
    }
  }
}

void ULabansegComponent::EndPlay(EEndPlayReason::Type Reason) {
  labanseg_stream_free(Stream);
  labanseg_skeleton_free(Skeleton);
  labanseg_model_free(Model);
  Stream = {};
  Skeleton = {};
  Model = {};
  Super::EndPlay(Reason);
}
