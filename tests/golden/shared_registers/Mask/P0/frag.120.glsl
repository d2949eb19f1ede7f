#version 120

uniform vec4 Globals[6];
uniform sampler2D SceneSampler;
uniform sampler2D MaskSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = (texture2D(SceneSampler, v_TEXCOORD0) * texture2D(MaskSampler, v_TEXCOORD0).x) * Globals[0].x;
}

