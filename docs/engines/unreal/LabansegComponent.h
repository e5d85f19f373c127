// LabansegComponent.h — an Unreal actor component that streams a skeletal mesh's bone world
// positions to liblabanseg each tick and broadcasts the segment events. NOT BUILT HERE.
// OnMotion fires once per motion the body stream decided (its `ended` event: final span and
// Effort, ~0.37 s after the motion ends); OnMotionStarted (provisional) and OnMotionCancelled
// (retracts that start) carry the same MotionId, for cues that may be withdrawn.
// Game module Build.cs: PublicDependencyModuleNames.AddRange(new[] {"Core", "CoreUObject",
// "Engine", "Labanseg"}).
#pragma once

#include "Components/ActorComponent.h"
#include "CoreMinimal.h"
#include "labanseg/labanseg.h"
#include "LabansegComponent.generated.h"

USTRUCT(BlueprintType)
struct FLabansegMotion {
  GENERATED_BODY()
  UPROPERTY(BlueprintReadOnly) int64 MotionId = 0;  // a started and its ended/cancelled share it
  UPROPERTY(BlueprintReadOnly) float StartSeconds = 0;
  UPROPERTY(BlueprintReadOnly) float EndSeconds = 0;
  UPROPERTY(BlueprintReadOnly) FString Limb;
  // OnMotion only: winning element per factor (Space, Time, Weight, Flow): 0 indulging,
  // 1 neutral, 2 condensing; confidence in [0, 1]; seconds from the motion's end to the event.
  UPROPERTY(BlueprintReadOnly) TArray<int32> Elements;
  UPROPERTY(BlueprintReadOnly) float Confidence = 0;
  UPROPERTY(BlueprintReadOnly) float LatencySeconds = 0;
};

DECLARE_DYNAMIC_MULTICAST_DELEGATE_OneParam(FOnLabansegMotion, const FLabansegMotion&, Motion);

UCLASS(ClassGroup = (Animation), meta = (BlueprintSpawnableComponent))
class ULabansegComponent : public UActorComponent {
  GENERATED_BODY()
 public:
  ULabansegComponent();
  UPROPERTY(EditAnywhere) FFilePath ModelFile;           // effort.lsm
  UPROPERTY(EditAnywhere) FComponentReference Mesh;      // the USkeletalMeshComponent to read
  UPROPERTY(BlueprintAssignable) FOnLabansegMotion OnMotion;           // body stream, ended
  UPROPERTY(BlueprintAssignable) FOnLabansegMotion OnMotionStarted;    // body stream, provisional
  UPROPERTY(BlueprintAssignable) FOnLabansegMotion OnMotionCancelled;  // body stream, retracted

 protected:
  void BeginPlay() override;
  void EndPlay(EEndPlayReason::Type Reason) override;
  void TickComponent(float DeltaTime, ELevelTick TickType, FActorComponentTickFunction* Tick) override;

 private:
  labanseg_model Model{};
  labanseg_skeleton Skeleton{};
  labanseg_stream Stream{};
  TArray<FName> Bones;
  TArray<float> Xyz;
};
