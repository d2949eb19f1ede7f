// Shared declarations, included with #include "inc/common.fxh" and
// #include <inc/common.fxh>: #pragma once keeps them single.
#pragma once

#include "transforms.fxh"

struct VSIn
{
    float4 Position : POSITION0;
    float3 Normal : NORMAL0;
    float2 UV : TEXCOORD0;
};

struct VSOut
{
    float4 Position : POSITION0;
    float2 UV : TEXCOORD0;
    float3 Normal : TEXCOORD1;
};
